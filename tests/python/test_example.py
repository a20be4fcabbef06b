"""examples/python/compare.py, as the README tells a user to run it, gives its PNG."""
import os
import subprocess
import sys

EXAMPLE = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "python", "compare.py")


def test_compare_example_writes_its_png(tmp_path):
    out = subprocess.run([sys.executable, EXAMPLE, "--out", str(tmp_path), "--jobs", "2"], check=True,
                         capture_output=True, text=True).stdout
    assert "27 trials" in out and "0 failed" in out, out
    png = tmp_path / "compare.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10000
    # a second run reads every trial back
    again = subprocess.run([sys.executable, EXAMPLE, "--out", str(tmp_path)], check=True, capture_output=True,
                           text=True).stdout
    assert "0 run now, 27 already recorded" in again, again

"""cmake --install puts the module into a prefix's site-packages, where Debian's python3 imports it."""
import os
import subprocess
import sys

import pytest


def test_the_installed_module_imports_and_runs_a_trial(tmp_path):
    build = os.environ.get("EXPLORA_BUILD_DIR")
    if not build:
        pytest.fail("EXPLORA_BUILD_DIR is not set: run these tests through ctest, which sets it")
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", build, "--prefix", str(prefix)], check=True, capture_output=True)
    site = prefix / "lib" / "python3" / "dist-packages"
    assert (site / "explora" / "__init__.py").exists()
    env = dict(os.environ, PYTHONPATH=str(site))
    code = ("import explora, sys; print(explora.__file__); "
            f"r = explora.run('small', robots=1, slam='none', seed=1, db={str(tmp_path / 't.db')!r}); "
            "print(r.status, r.termination)")
    out = subprocess.run([sys.executable, "-c", code], env=env, check=True, capture_output=True, text=True,
                         cwd=str(tmp_path)).stdout.split("\n")
    assert out[0].startswith(str(site)), out  # this copy, not the build tree's
    assert out[1] == "finished done"

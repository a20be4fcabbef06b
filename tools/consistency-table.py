#!/usr/bin/python3
"""Issue 16 item 1 over several trajectories: `explora consistency` once per seed, one markdown row each.

  tools/consistency-table.py blocks --robots 3 --duration 600              # seeds 1-5, known ids
  tools/consistency-table.py small --robots 1 --duration 300 --seeds 1 2 3 --set slam.ekf.update_iterations=5

Each seed's exploration is a different true trajectory; each row is 50 (--runs) Monte-Carlo runs
of the EKF on it (docs/slam.md, "Monte-Carlo consistency"). The issue's target is 90 % of the
robot-steps in band for every trajectory. Known association unless --set changes it. Python's
standard library only.
"""
import argparse
import json
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario")
    ap.add_argument("--robots", type=int, default=1)
    ap.add_argument("--duration", type=float, default=300.0, help="s simulated")
    ap.add_argument("--runs", type=int, default=50)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    ap.add_argument("--set", action="append", default=[], help="key.path=value, passed on (repeatable)")
    ap.add_argument("--explora", default="build/cli/explora")
    a = ap.parse_args()
    sets = ["slam.ekf.association=known"] + a.set
    print(f"| {a.scenario}, {a.robots} robot(s), {a.duration:g} s, {a.runs} runs | in band | above / below "
          "| mean NEES | worst run's NEES | single runs in chi2(3) bounds |")
    print("| --- | --- | --- | --- | --- | --- |")
    failures = 0
    band = ""
    for seed in a.seeds:
        cmd = [a.explora, "consistency", a.scenario, "--robots", str(a.robots), "--slam", "ekf", "--seed", str(seed),
               "--runs", str(a.runs), "--duration", str(a.duration), "--json"]
        for s in sets:
            cmd += ["--set", s]
        out = subprocess.run(cmd, capture_output=True, text=True)
        if out.returncode != 0:
            print(f"| seed {seed} | failed: {out.stderr.strip()} | | | | |")
            failures += 1
            continue
        d = json.loads(out.stdout)
        band = f"; band [{d['band'][0]:.2f}, {d['band'][1]:.2f}]"
        print(f"| seed {seed} | {100 * d['fraction_in_band']:.1f} % | {100 * d['fraction_above_band']:.1f} % / "
              f"{100 * d['fraction_below_band']:.1f} % | {d['nees_mean']:.2f} | {max(d['run_nees_mean']):.1f} "
              f"| {100 * d['single_run_in_bounds']:.1f} % |")
        sys.stdout.flush()
    print(f"\n{' '.join(sets)}{band}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Figures of the Python module (docs/benchmarks.md, "Python"):
 1. a strategy written in Python against the same rule in C++ (nearest frontier), whole trials
    with the same inputs, which give the same result: wall time ratio;
 2. explora.open(db).trials() on a campaign of 1,000 trials (issue 19: at most 2 s).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--dir DIR]
"""
import argparse
import os
import statistics
import tempfile
import time

import explora
from explora.strategies import NearestFrontier


explora.register_strategy(NearestFrontier, "nearest-python")

parser = argparse.ArgumentParser()
parser.add_argument("--dir", default=None, help="scratch directory (default: a temporary one)")
args = parser.parse_args()
work = args.dir or tempfile.mkdtemp(prefix="explora-python-bench-")
os.makedirs(work, exist_ok=True)

print("1. Python strategy against the C++ rule (nearest frontier, slam none; median of 3 runs, a fresh db each)")
print(f"{'scenario':10} {'robots':>6} {'C++ s':>8} {'Python s':>9} {'ratio':>6} {'replans':>8} {'per replan ms':>14}  same result")
for scenario, robots in [("small", 1), ("small", 3), ("blocks", 3), ("blocks", 5)]:
    times = {}
    results = {}
    for planner in ("nearest-frontier", "nearest-python"):
        runs = []
        for i in range(3):
            db = os.path.join(work, f"s-{scenario}-{robots}-{planner}-{i}.db")
            if os.path.exists(db):
                os.remove(db)
            t0 = time.perf_counter()
            results[planner] = explora.run(scenario, planner=planner, robots=robots, slam="none", seed=1, db=db)
            runs.append(time.perf_counter() - t0)
        times[planner] = statistics.median(runs)
        last_db = db
    events = explora.open(last_db).events(results["nearest-python"].trial_id)
    replans = int((events.type == "PLAN").sum())
    same = all(results["nearest-python"][k] == results["nearest-frontier"][k]
               for k in ("exploration_time_s", "steps", "path_length_m", "explored_fraction"))
    extra_ms = 1000 * (times["nearest-python"] - times["nearest-frontier"]) / max(replans, 1)
    print(f"{scenario:10} {robots:>6} {times['nearest-frontier']:8.3f} {times['nearest-python']:9.3f} "
          f"{times['nearest-python'] / times['nearest-frontier']:6.2f} {replans:8d} {extra_ms:14.2f}  {same}")

print("\n2. trials() of a campaign of 1,000 trials")
campaign = os.path.join(work, "thousand.yaml")
with open(campaign, "w") as f:
    f.write("name: thousand\nscenarios: [small]\nplanners: [nearest-frontier, coordinated]\nslam: [none]\n"
            "robots: [1, 2]\nseeds: {count: 250}\n")
db = os.path.join(work, "thousand.db")
t0 = time.perf_counter()
counts = explora.campaign(campaign, db=db)
print(f"campaign: {counts['total']} trials ({counts['already_recorded']} already recorded) in {time.perf_counter() - t0:.1f} s")
runs = []
for _ in range(5):
    t0 = time.perf_counter()
    frame = explora.open(db).trials()
    runs.append(time.perf_counter() - t0)
print(f"trials(): {len(frame)} rows x {frame.shape[1]} columns in {min(runs):.3f} s best, "
      f"{statistics.median(runs):.3f} s median of 5 (target: at most 2 s)")

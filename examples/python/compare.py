#!/usr/bin/python3
"""A small comparison from Python: runs a campaign (3 strategies x 1, 2 and 3 robots x 3 seeds on
the bundled `small` scenario, EKF SLAM), reads it back as a DataFrame and draws exploration time
against team size per strategy into a PNG.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/compare.py [--out DIR] [--jobs N]

The campaign is resumable: a second run reads the trials back from DIR/compare.db.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

import explora  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
parser.add_argument("--out", default="out/python", help="directory for compare.db and compare.png")
parser.add_argument("--jobs", type=int, default=0, help="worker threads (0: one per core)")
args = parser.parse_args()
os.makedirs(args.out, exist_ok=True)

campaign = os.path.join(args.out, "compare.yaml")
with open(campaign, "w") as f:
    f.write("name: python-compare\nscenarios: [small]\nplanners: [nearest-frontier, coordinated, market]\n"
            "slam: [ekf]\nrobots: [1, 2, 3]\nseeds: {count: 3}\n")
db = os.path.join(args.out, "compare.db")
counts = explora.campaign(campaign, db=db, jobs=args.jobs)
print(f"campaign: {counts['total']} trials, {counts['finished']} run now, {counts['already_recorded']} already "
      f"recorded, {counts['failed']} failed -> {db}")

trials = explora.open(db).trials()
trials = trials[trials.status == "finished"]
table = trials.groupby(["planner", "robots"]).exploration_time_s.agg(["mean", "std", "count"])
print(table.round(1).to_string())

fig, ax = plt.subplots(figsize=(6, 4))
for planner, rows in table.groupby(level="planner"):
    robots = rows.index.get_level_values("robots")
    ax.errorbar(robots, rows["mean"], yerr=rows["std"], marker="o", capsize=3, label=planner)
ax.set_xlabel("robots")
ax.set_ylabel("exploration time [s] (mean, std over seeds)")
ax.set_xticks(sorted(trials.robots.unique()))
n = int(table["count"].min())
ax.set_title(f"small, EKF: {n} seeds per point")
ax.legend()
fig.tight_layout()
png = os.path.join(args.out, "compare.png")
fig.savefig(png, dpi=120)
print(f"wrote {png}")

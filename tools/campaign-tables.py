#!/usr/bin/python3
"""Markdown tables of a campaign database for docs/results.md and docs/slam.md.

  tools/campaign-tables.py exploration DB   # per scenario and team size: issue 16 item 4's targets
  tools/campaign-tables.py floors DB        # per floor, team size and strategy: issue 18 item 4
  tools/campaign-tables.py accuracy DB      # per team size: issue 16 item 5's figures
  tools/campaign-tables.py coverage DB      # explored (the team's grid) beside seen (the true poses)

Reads the trials table (metrics_json) and the events table; writes nothing. Python's standard
library only (sqlite3), so it runs wherever the database is.
"""
import json
import os
import sqlite3
import statistics
import subprocess
import sys


def trials(db):
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    rows = con.execute(
        "select trial_id, scenario_name, planner, robots, seed, status, termination, metrics_json, code_version "
        "from trials order by scenario_name, robots, planner, seed").fetchall()
    out = []
    for tid, scen, planner, robots, seed, status, term, mj, version in rows:
        m = json.loads(mj) if mj else {}
        out.append(dict(id=tid, scenario=scen, planner=planner, robots=robots, seed=seed, status=status,
                        termination=term, m=m, version=version))
    return con, out


def groups(rows, *keys):
    g = {}
    for r in rows:
        g.setdefault(tuple(r[k] for k in keys), []).append(r)
    return g


def pct(x):
    return f"{100 * x:.1f} %"


def exploration(db):
    _, rows = trials(db)
    rows = [r for r in rows if r["status"] == "finished"]
    print("| scenario | N | trials | done | group means (lowest strategy) | lowest trial | target | groups not meeting it |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for (scen, n), rs in sorted(groups(rows, "scenario", "robots").items()):
        by = groups(rs, "planner")
        means = {p: statistics.mean(r["m"]["explored_fraction"] for r in v) for (p,), v in by.items()}
        lo_p = min(means, key=means.get)
        worst = min(rs, key=lambda r: r["m"]["explored_fraction"])
        target = 0.90 if n == 1 else 0.95
        miss = [p for p, v in means.items() if v < target]
        if n > 1:
            miss += [f"{p} (a trial < 85 %)" for (p,), v in by.items()
                     if min(r["m"]["explored_fraction"] for r in v) < 0.85 and p not in miss]
        done = sum(r["termination"] == "done" for r in rs)
        print(f"| {scen} | {n} | {len(rs)} | {done} | {pct(means[lo_p])} ({lo_p}) - {pct(max(means.values()))} | "
              f"{pct(worst['m']['explored_fraction'])} ({worst['planner']}, seed {worst['seed']}, {worst['termination']}) | "
              f"{'>= 90 % mean' if n == 1 else '>= 95 % mean, no trial < 85 %'} | {', '.join(sorted(miss)) or 'none'} |")
    print()
    print("| scenario | N | strategy | explored mean | lowest | time mean [s] | map RMS mean [m] |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for (scen, n, p), rs in sorted(groups(rows, "scenario", "robots", "planner").items()):
        ex = [r["m"]["explored_fraction"] for r in rs]
        rms = [r["m"]["map_error_rms_m"] for r in rs if r["m"].get("map_error_rms_m") is not None]
        print(f"| {scen} | {n} | {p} | {pct(statistics.mean(ex))} | {pct(min(ex))} | "
              f"{statistics.mean(r['m']['exploration_time_s'] for r in rs):.0f} | "
              f"{statistics.mean(rms):.2f} |" if rms else "|")
    print()
    print("code versions:", ", ".join(sorted({r["version"] for r in rows})))


def event_counts(con, tid):
    counts = dict(con.execute("select type, count(*) from events where trial_id = ? group by type", (tid,)).fetchall())
    abandoned = con.execute("select count(*) from events where trial_id = ? and type = 'NO_PROGRESS' "
                            "and json_extract(data_json, '$.abandoned') = 1", (tid,)).fetchone()[0]
    return counts, abandoned


def floors(db):
    con, rows = trials(db)
    print("| floor | N | strategy | trials | ended | explored, mean (lowest) | simulated time | NO_PROGRESS a trial (abandoning) | CONTACT cells a trial |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    summary = {}
    for (scen, n, p), rs in sorted(groups(rows, "scenario", "robots", "planner").items()):
        fin = [r for r in rs if r["status"] == "finished"]
        ended = {}
        for r in rs:
            ended[r["termination"] or r["status"]] = ended.get(r["termination"] or r["status"], 0) + 1
        ex = [r["m"]["explored_fraction"] for r in fin]
        t = [r["m"]["exploration_time_s"] for r in fin]
        ev = [event_counts(con, r["id"]) for r in fin]
        npg = [c.get("NO_PROGRESS", 0) for c, _ in ev]
        ab = [a for _, a in ev]
        ct = [c.get("CONTACT", 0) for c, _ in ev]
        summary.setdefault((scen, n), []).append((p, statistics.mean(ex) if ex else float("nan"), min(ex) if ex else float("nan")))
        print(f"| {scen} | {n} | {p} | {len(rs)} | {', '.join(f'{v} {k}' for k, v in sorted(ended.items()))} | "
              f"{pct(statistics.mean(ex))} ({pct(min(ex))}) | {min(t):.0f}-{max(t):.0f} s | "
              f"{min(npg)}-{max(npg)} ({min(ab)}-{max(ab)}) | {min(ct)}-{max(ct)} |" if ex else f"| {scen} | {n} | {p} | {len(rs)} | none finished |")
    print()
    print("| floor | N | strategies meeting 97 % (mean and lowest) | missing |")
    print("| --- | --- | --- | --- |")
    for (scen, n), v in sorted(summary.items()):
        ok = [p for p, mean, low in v if mean >= 0.97 and low >= 0.97]
        miss = [f"{p} ({pct(mean)}, lowest {pct(low)})" for p, mean, low in v if not (mean >= 0.97 and low >= 0.97)]
        print(f"| {scen} | {n} | {len(ok)} of {len(v)} | {', '.join(miss) or 'none'} |")
    print()
    print("code versions:", ", ".join(sorted({r["version"] for r in rows})))


def accuracy(db):
    _, rows = trials(db)
    rows = [r for r in rows if r["status"] == "finished"]
    print("| robots | landmark RMS mean (worst) | mapped / seen | pose NEES mean | in bounds | explored mean (lowest) | precision / recall |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for (n,), rs in sorted(groups(rows, "robots").items()):
        m = [r["m"] for r in rs]
        rms = [x["map_error_rms_m"] for x in m]
        ratio = [x["landmarks_mapped"] / x["landmarks_seen"] for x in m if x["landmarks_seen"]]
        print(f"| {n} | {statistics.mean(rms):.2f} m ({max(rms):.2f} m) | {min(ratio):.2f}-{max(ratio):.2f} | "
              f"{statistics.mean(x['nees_mean'] for x in m):.2f} | {pct(statistics.mean(x['nees_in_bounds_fraction'] for x in m))} | "
              f"{pct(statistics.mean(x['explored_fraction'] for x in m))} ({pct(min(x['explored_fraction'] for x in m))}) | "
              f"{statistics.mean(x['association_precision'] for x in m):.3f} / {statistics.mean(x['association_recall'] for x in m):.2f} |")
        print("|  | per seed RMS: " + ", ".join(f"{r['seed']}: {r['m']['map_error_rms_m']:.2f}" for r in sorted(rs, key=lambda r: r['seed'])) + " | | | | | |")
    print()
    print("code versions:", ", ".join(sorted({r["version"] for r in rows})))


def coverage(db):
    # `explora coverage` replays the true poses; EXPLORA names the binary (default: this checkout's build)
    explora = os.environ.get("EXPLORA", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "cli", "explora"))
    out = subprocess.run([explora, "coverage", db, "--json"], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"{explora} coverage {db}: {out.stderr.strip()}")
    rows = [json.loads(line) for line in out.stdout.splitlines() if line.strip()]
    print("| scenario | N | strategy | trials | explored, the team's grid: mean (lowest) | seen from the true poses: mean (lowest) | trials under 90 % explored: explored -> seen (end) |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for (scen, n, p), rs in sorted(groups(rows, "scenario", "robots", "planner").items()):
        ex = [r["explored_fraction"] for r in rs]
        seen = [r["seen_fraction"] for r in rs]
        low = [f"{pct(r['explored_fraction'])} -> {pct(r['seen_fraction'])} ({r['termination']})"
               for r in sorted(rs, key=lambda r: r["seed"]) if r["explored_fraction"] < 0.9]
        print(f"| {scen} | {n} | {p} | {len(rs)} | {pct(statistics.mean(ex))} ({pct(min(ex))}) | "
              f"{pct(statistics.mean(seen))} ({pct(min(seen))}) | {', '.join(low)} |")
    print()
    print(f"{len(rows)} finished trials; seen: the share of the reachable space that noiseless scans from "
          "every recorded true pose mark known")


if __name__ == "__main__":
    modes = {"exploration": exploration, "floors": floors, "accuracy": accuracy, "coverage": coverage}
    if len(sys.argv) != 3 or sys.argv[1] not in modes:
        sys.exit(__doc__)
    modes[sys.argv[1]](sys.argv[2])

# Issue 18 item 4 with SLAM: campaigns/whole-floors.yaml with the default EKF instead of the true
# pose (7 x 2 x 3 x 5 = 210 trials); the target is at least 90 % of the reachable space explored.
# docs/results.md reports on what of it has run.
#   explora campaign run campaigns/whole-floors-ekf.yaml --db out/whole-floors-ekf.db --jobs 2
name: whole-floors-ekf
scenarios: [../scenarios/maps/willow_garage_full.yaml, ../scenarios/maps/mit_stata_basement.yaml]
planners: [nearest-frontier, cost-utility, reactive, coordinated, market, integrated, hybrid]
slam: [ekf]
robots: [3, 5, 10]
seeds: {count: 5}

# Issue 16, item 4: does SLAM cut exploration short? Every strategy on `blocks` and `rooms` with
# the default EKF, 1, 3 and 5 robots, seeds 1-10 (7 x 2 x 3 x 10 = 420 trials; about 1 h 40 min
# on 2 cores). docs/slam.md reports the explored fractions.
#   explora campaign run campaigns/slam-exploration.yaml --db out/slam-exploration.db --jobs 2
name: slam-exploration
scenarios: [blocks, rooms]
planners: [nearest-frontier, cost-utility, reactive, coordinated, market, integrated, hybrid]
slam: [ekf]
robots: [1, 3, 5]
seeds: {count: 10}

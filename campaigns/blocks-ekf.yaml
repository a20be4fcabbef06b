# The strategy comparison of docs/results.md: every strategy on `blocks` with the EKF, 1, 3 and 5
# robots, 5 seeds each (7 x 3 x 5 = 105 trials).
#   explora campaign run campaigns/blocks-ekf.yaml --db out/blocks-ekf.db
#   explora report out/blocks-ekf.db -o out/blocks-ekf
name: blocks-ekf
scenarios: [blocks]
planners: [nearest-frontier, cost-utility, reactive, coordinated, market, integrated, hybrid]
slam: [ekf]
robots: [1, 3, 5]
seeds: {count: 5}

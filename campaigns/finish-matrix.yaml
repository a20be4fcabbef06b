# Does every strategy finish `blocks` and `rooms` with 1, 3 and 5 robots, with the EKF and the
# particle filter, inside the step cap? One seed per cell (7 x 2 x 2 x 3 = 84 trials); the
# blocks x ekf cells are also trials of campaigns/blocks-ekf.yaml (same ids).
#   explora campaign run campaigns/finish-matrix.yaml --db out/finish-matrix.db
name: finish-matrix
scenarios: [blocks, rooms]
planners: [nearest-frontier, cost-utility, reactive, coordinated, market, integrated, hybrid]
slam: [ekf, pf]
robots: [1, 3, 5]
seeds: [1]

# Issue 16, item 5: map accuracy and pose consistency of the default EKF (appearance association,
# pixel-space stereo, first-estimate Jacobians) on `blocks` with nearest-frontier exploration,
# 1, 3 and 5 robots, seeds 1-10 (30 trials). docs/slam.md reports it.
#   explora campaign run campaigns/slam-accuracy.yaml --db out/slam-accuracy.db --jobs 2
#   explora summary out/slam-accuracy.db
name: slam-accuracy
scenarios: [blocks]
planners: [nearest-frontier]
slam: [ekf]
robots: [1, 3, 5]
seeds: {count: 10}

# The demo campaign of `make demo`: every strategy on the bundled `small` scenario, with 1 and 3
# robots, EKF SLAM and 2 seeds (7 x 2 x 2 = 28 trials). docs/campaigns.md describes every key.
#   explora campaign plan campaigns/demo.yaml
#   explora campaign run campaigns/demo.yaml --db out/demo/demo.db
name: demo
scenarios: [small]
planners: [nearest-frontier, cost-utility, reactive, coordinated, market, integrated, hybrid]
slam: [ekf]
robots: [1, 3]
seeds: {count: 2}

name: seed
scenarios: [small]
planners: [nearest-frontier, market]
slam: [none, ekf]
robots: [1, 3]
seeds: {count: 2}
sweep:
  simulation.max_steps: [100, 200]

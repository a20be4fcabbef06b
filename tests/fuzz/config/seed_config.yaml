robots: 2
seed: 7
planner:
  name: cost-utility
slam:
  backend: ekf
  ekf:
    association: jcbb
grid:
  resolution: 0.1
simulation:
  max_steps: 100

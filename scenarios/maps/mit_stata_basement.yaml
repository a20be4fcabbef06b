# The MIT Stata Center basement (mit-racecar/racecar_simulator's stata_basement.png, 87 m x 66 m
# at 5.04 cm/px; a loop of corridors), read from ../shared/data beside the checkout
# (docs/maps.md). The 85 % unknown outside the corridors counts as solid.
name: mit_stata_basement
map: ../../../shared/data/mit_stata_basement/stata_basement.yaml
landmarks:
  generate: {spacing: 1.27, height: 1.0, jitter: 0.0, seed: 1}
robots:
  placement: grouped-random

# MIT building 31 (mit-racecar/racecar_simulator's building_31.png, 35 m x 32 m at 5 cm/px; a
# binary map with no unknown cells), read from ../shared/data beside the checkout (docs/maps.md).
name: mit_building_31
map: ../../../shared/data/mit_building_31/building_31.yaml
landmarks:
  generate: {spacing: 1.27, height: 1.0, jitter: 0.0, seed: 1}
robots:
  placement: grouped-random

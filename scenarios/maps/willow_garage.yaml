# Willow Garage's office floor (ROS navigation_tutorials' willow-full-0.05.pgm, 58 m x 47 m at
# 5 cm/px), read from ../shared/data beside the checkout (docs/maps.md). Unknown cells count as
# solid, so robots stay in the mapped free space; landmarks stand along the occupied boundaries.
# The crop: the south-west quarter (30 m x 22 m: offices, labs and the south corridor loop), for
# quick trials; the whole floor is willow_garage_full.yaml.
name: willow_garage
map: ../../../shared/data/willow_garage/willow_garage.yaml
bounds: [0, 0, 30, 22]
landmarks:
  generate: {spacing: 1.27, height: 1.0, jitter: 0.0, seed: 1}
robots:
  placement: grouped-random

# The whole Willow Garage office floor (ROS navigation_tutorials' willow-full-0.05.pgm, 58 m x
# 47 m at 5 cm/px), read from ../shared/data beside the checkout (docs/maps.md): issue 18's
# building. Unknown cells count as solid, so robots stay in the mapped free space; landmarks
# stand along the occupied boundaries. The grouped start is drawn in the largest part of the floor
# that the footprint can reach (robot.passage_clearance), not in a room whose door it cannot pass.
name: willow_garage_full
map: ../../../shared/data/willow_garage/willow_garage.yaml
landmarks:
  generate: {spacing: 1.27, height: 1.0, jitter: 0.0, seed: 1}
robots:
  placement: grouped-random

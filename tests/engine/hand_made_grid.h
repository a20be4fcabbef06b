// A hand-made occupancy grid for tests: width x height cells of 10 cm from the origin, every cell
// forced to one state. The counting model makes a forced free cell read 0 % and an occupied one
// 100 %, which keeps the path costs' penalties easy to compute by hand.
#pragma once

#include "explora/occupancy_grid.h"

namespace explora::testing {

inline OccupancyGrid hand_made_grid(int width, int height, CellState fill_state) {
  GridGeometry g;
  g.resolution = 0.1;
  g.width = width;
  g.height = height;
  GridConfig config;
  config.model = "counting";
  OccupancyGrid grid(g, config);
  for (int c = 0; c < g.size(); ++c) grid.set_state(c, fill_state);
  return grid;
}

}  // namespace explora::testing

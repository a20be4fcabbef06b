// Sight on the team's grid: the Bresenham line between two cells, blocked by occupied cells only.
#pragma once

#include <cstdlib>

#include "explora/occupancy_grid.h"

namespace explora {

/// True when every cell of the Bresenham line after (x0, y0) up to (x1, y1) lies in the grid and
/// is not occupied; unknown cells do not block sight, nor does the start cell (the robot's own).
inline bool grid_line_of_sight(const OccupancyGrid& grid, int x0, int y0, int x1, int y1) {
  const GridGeometry& g = grid.geometry();
  const std::uint8_t* st = grid.states().data();
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int x = x0, y = y0, err = dx + dy;
  while (x != x1 || y != y1) {
    const int e2 = 2 * err;
    if (e2 >= dy) { err += dy; x += sx; }
    if (e2 <= dx) { err += dx; y += sy; }
    if (!g.in_bounds(x, y) || st[g.index(x, y)] == kOccupiedCell) return false;
  }
  return true;
}

}  // namespace explora

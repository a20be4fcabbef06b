#include "planners/visible_utility.h"

#include <cmath>

#include "explora/geometry.h"

namespace explora {

int VisibleRegion::count_unknown(const OccupancyGrid& grid, int center, int radius_cells) {
  const std::uint8_t* st = grid.states().data();
  int unknown = 0;
  for_each_visible(grid, center, radius_cells,
                   [&](int c) { unknown += st[c] == static_cast<std::uint8_t>(CellState::kUnknown); });
  return unknown;
}

double visible_unknown_utility(VisibleRegion& region, const OccupancyGrid& grid, int center, double radius_m) {
  const double r = radius_m / grid.geometry().resolution;
  const int unknown = region.count_unknown(grid, center, static_cast<int>(std::lround(r)));
  return unknown / (kPi * r * r);
}

}  // namespace explora

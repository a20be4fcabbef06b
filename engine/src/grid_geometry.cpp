// The raster that the truth grid and the estimated occupancy grid share.
#include "explora/grid_geometry.h"

#include <algorithm>
#include <cassert>

namespace explora {

GridGeometry GridGeometry::covering(const Bounds& bounds, double resolution, double margin) {
  assert(resolution > 0.0 && margin >= 0.0);
  GridGeometry g;
  g.origin_x = bounds.xmin - margin;
  g.origin_y = bounds.ymin - margin;
  g.resolution = resolution;
  // a relative epsilon keeps 54 m / 0.1 m at 540 cells instead of 541 from rounding
  const double w = (bounds.width() + 2.0 * margin) / resolution;
  const double h = (bounds.height() + 2.0 * margin) / resolution;
  g.width = std::max(1, static_cast<int>(std::ceil(w * (1.0 - 1e-12) - 1e-9)));
  g.height = std::max(1, static_cast<int>(std::ceil(h * (1.0 - 1e-12) - 1e-9)));
  return g;
}

}  // namespace explora

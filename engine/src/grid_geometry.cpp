// The raster that the truth grid and the estimated occupancy grid share.
#include "explora/grid_geometry.h"

#include <algorithm>
#include <cassert>
#include <limits>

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

std::size_t nearest_path_cell(const GridGeometry& g, const std::vector<int>& path, const Eigen::Vector2d& p) {
  std::size_t nearest = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < path.size(); ++k)
    if (const double d2 = (g.cell_center(path[k]) - p).squaredNorm(); d2 < best) {
      best = d2;
      nearest = k;
    }
  return nearest;
}

}  // namespace explora

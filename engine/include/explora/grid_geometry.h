// The raster shared by the truth grid and the estimated occupancy grid: same origin, same
// resolution, same size, so cell indices compare directly.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "explora/geometry.h"

namespace explora {

struct GridGeometry {
  double origin_x = 0.0;    // m, world x of the lower-left corner of cell (0, 0)
  double origin_y = 0.0;    // m
  double resolution = 0.1;  // m per cell
  int width = 0;            // cells along x
  int height = 0;           // cells along y

  /// The raster covering `bounds` plus `margin` metres on every side.
  static GridGeometry covering(const Bounds& bounds, double resolution, double margin);

  int size() const { return width * height; }
  bool in_bounds(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width && iy < height; }
  int index(int ix, int iy) const { return iy * width + ix; }
  int cell_x(int index) const { return index % width; }
  int cell_y(int index) const { return index / width; }
  int world_to_cell_x(double x) const { return static_cast<int>(std::floor((x - origin_x) / resolution)); }
  int world_to_cell_y(double y) const { return static_cast<int>(std::floor((y - origin_y) / resolution)); }
  /// Index of the cell holding (x, y), or -1 outside the raster.
  int index_at(double x, double y) const {
    const int ix = world_to_cell_x(x), iy = world_to_cell_y(y);
    return in_bounds(ix, iy) ? index(ix, iy) : -1;
  }
  /// Index of the cell holding (x, y), or of the raster's cell nearest it outside (an estimated
  /// pose may stray past the edge).
  int clamped_index_at(double x, double y) const {
    return index(std::clamp(world_to_cell_x(x), 0, width - 1), std::clamp(world_to_cell_y(y), 0, height - 1));
  }
  Eigen::Vector2d cell_center(int ix, int iy) const {
    return {origin_x + (ix + 0.5) * resolution, origin_y + (iy + 0.5) * resolution};
  }
  Eigen::Vector2d cell_center(int index) const { return cell_center(cell_x(index), cell_y(index)); }
  bool operator==(const GridGeometry&) const = default;
};

/// The position in `path` (cell indices) of its first cell whose centre is nearest `p` (m); 0 for
/// an empty path. Where a robot is along a path planned a few steps ago.
std::size_t nearest_path_cell(const GridGeometry& g, const std::vector<int>& path, const Eigen::Vector2d& p);

}  // namespace explora

// The utility of a candidate destination (reference 2.2): U(a) = Unex(a) / (pi r^2), the unknown
// cells of the ray-cast visible region of radius r around a, over the disc's area. Rays stop at
// occupied cells (no dilation) and at the grid's edge, never at unknown cells. Shared by the
// cost-utility, market and integrated strategies.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "explora/occupancy_grid.h"

namespace explora {

class VisibleRegion {
 public:
  /// Calls f(cell) once for every cell visible from `center` within `radius_cells` (the centre and
  /// the occupied cells that stop a ray included). Rays go from the centre to every cell of the
  /// border of the (2r+1)^2 square and are clipped to the disc.
  template <class F> void for_each_visible(const OccupancyGrid& grid, int center, int radius_cells, F&& f);
  /// Unknown cells visible from `center` within `radius_cells`, each counted once.
  int count_unknown(const OccupancyGrid& grid, int center, int radius_cells);

 private:
  template <class F> void cast(const OccupancyGrid& grid, int cx, int cy, int tx, int ty, int r2, F& f);

  std::vector<std::uint32_t> stamp_;  // stamp_[cell] == generation_: already visited by this query
  std::uint32_t generation_ = 0;
};

/// U(a) of reference 2.2 for the cell `center`: visible unknown cells within radius_m over
/// pi (radius_m / resolution)^2. In [0, 1] up to the discretisation of the disc.
double visible_unknown_utility(VisibleRegion& region, const OccupancyGrid& grid, int center, double radius_m);

template <class F>
void VisibleRegion::cast(const OccupancyGrid& grid, int cx, int cy, int tx, int ty, int r2, F& f) {
  const GridGeometry& g = grid.geometry();
  const std::uint8_t* st = grid.states().data();
  // Bresenham from (cx, cy) towards (tx, ty), skipping the centre (visited once by the caller)
  const int dx = tx > cx ? tx - cx : cx - tx, dy = ty > cy ? ty - cy : cy - ty;
  const int sx = tx > cx ? 1 : -1, sy = ty > cy ? 1 : -1;
  int x = cx, y = cy, err = dx - dy;
  while (x != tx || y != ty) {
    const int e2 = 2 * err;
    if (e2 > -dy) { err -= dy; x += sx; }
    if (e2 < dx) { err += dx; y += sy; }
    if (!g.in_bounds(x, y)) return;
    if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > r2) return;
    const int c = g.index(x, y);
    if (stamp_[static_cast<std::size_t>(c)] != generation_) {
      stamp_[static_cast<std::size_t>(c)] = generation_;
      f(c);
    }
    if (st[c] == static_cast<std::uint8_t>(CellState::kOccupied)) return;
  }
}

template <class F>
void VisibleRegion::for_each_visible(const OccupancyGrid& grid, int center, int radius_cells, F&& f) {
  const GridGeometry& g = grid.geometry();
  if (stamp_.size() != static_cast<std::size_t>(g.size())) {
    stamp_.assign(static_cast<std::size_t>(g.size()), 0);
    generation_ = 0;
  }
  if (++generation_ == 0) {  // wrapped: old stamps could match again
    std::fill(stamp_.begin(), stamp_.end(), 0);
    generation_ = 1;
  }
  const int cx = g.cell_x(center), cy = g.cell_y(center), r = radius_cells, r2 = r * r;
  stamp_[static_cast<std::size_t>(center)] = generation_;
  f(center);
  if (r <= 0 || grid.state(center) == CellState::kOccupied) return;
  for (int i = -r; i < r; ++i) {  // the square's border, each cell once
    cast(grid, cx, cy, cx + i, cy - r, r2, f);
    cast(grid, cx, cy, cx + r, cy + i, r2, f);
    cast(grid, cx, cy, cx - i, cy + r, r2, f);
    cast(grid, cx, cy, cx - r, cy - i, r2, f);
  }
}

}  // namespace explora

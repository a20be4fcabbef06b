#include "planners/safe_zone.h"

#include <algorithm>
#include <array>

namespace explora {

namespace {

std::uint32_t next_generation(std::vector<std::uint32_t>& stamp, std::uint32_t& generation, int cells) {
  if (stamp.size() != static_cast<std::size_t>(cells)) {
    stamp.assign(static_cast<std::size_t>(cells), 0);
    generation = 0;
  }
  if (++generation == 0) {  // wrapped: old stamps could match again
    std::fill(stamp.begin(), stamp.end(), 0);
    generation = 1;
  }
  return generation;
}

}  // namespace

bool SafeZone::blocked(int x, int y) const {
  const int lx = x - (cx_ - r_ - 1), ly = y - (cy_ - r_ - 1);
  if (lx < 0 || ly < 0 || lx >= side_ || ly >= side_) return true;
  return blocked_[static_cast<std::size_t>(ly * side_ + lx)] != 0;
}

void SafeZone::compute(const OccupancyGrid& grid, int center, int radius_cells, int dilation_cells) {
  const GridGeometry& g = grid.geometry();
  const std::uint8_t* st = grid.states().data();
  next_generation(stamp_, generation_, g.size());
  cx_ = g.cell_x(center), cy_ = g.cell_y(center), r_ = std::max(0, radius_cells);
  side_ = 2 * r_ + 3;
  const int x0 = cx_ - r_ - 1, y0 = cy_ - r_ - 1, d = std::max(0, dilation_cells);

  // blocked cells of the square (plus a ring for the gateway test): outside the grid, or near an
  // occupied cell; near the centre only the occupied cells themselves
  blocked_.assign(static_cast<std::size_t>(side_ * side_), 0);
  for (int ly = 0; ly < side_; ++ly)
    for (int lx = 0; lx < side_; ++lx)
      if (!g.in_bounds(x0 + lx, y0 + ly)) blocked_[static_cast<std::size_t>(ly * side_ + lx)] = 1;
  const int free_near = (d + 1) * (d + 1);
  for (int y = std::max(0, y0 - d); y <= std::min(g.height - 1, y0 + side_ - 1 + d); ++y)
    for (int x = std::max(0, x0 - d); x <= std::min(g.width - 1, x0 + side_ - 1 + d); ++x) {
      if (st[g.index(x, y)] != static_cast<std::uint8_t>(CellState::kOccupied)) continue;
      for (int ey = -d; ey <= d; ++ey)
        for (int ex = -d; ex <= d; ++ex) {
          if (ex * ex + ey * ey > d * d) continue;
          const int lx = x + ex - x0, ly = y + ey - y0;
          if (lx < 0 || ly < 0 || lx >= side_ || ly >= side_) continue;
          const int ox = x + ex - cx_, oy = y + ey - cy_;
          if ((ex != 0 || ey != 0) && ox * ox + oy * oy <= free_near) continue;
          blocked_[static_cast<std::size_t>(ly * side_ + lx)] = 1;
        }
    }

  cells_.clear();
  stamp_[static_cast<std::size_t>(center)] = generation_;
  cells_.push_back(center);
  if (r_ == 0 || st[center] == static_cast<std::uint8_t>(CellState::kOccupied)) return;
  for (int i = -r_; i < r_; ++i) {  // the square's border, each cell once
    cast(grid, cx_ + i, cy_ - r_);
    cast(grid, cx_ + r_, cy_ + i);
    cast(grid, cx_ - i, cy_ + r_);
    cast(grid, cx_ - r_, cy_ - i);
  }
}

void SafeZone::cast(const OccupancyGrid& grid, int tx, int ty) {
  const GridGeometry& g = grid.geometry();
  const int dx = std::abs(tx - cx_), dy = std::abs(ty - cy_);
  const int sx = tx > cx_ ? 1 : -1, sy = ty > cy_ ? 1 : -1, r2 = r_ * r_;
  int x = cx_, y = cy_, err = dx - dy;
  while (x != tx || y != ty) {
    const int e2 = 2 * err;
    if (e2 > -dy) { err -= dy; x += sx; }
    if (e2 < dx) { err += dx; y += sy; }
    if ((x - cx_) * (x - cx_) + (y - cy_) * (y - cy_) > r2 || blocked(x, y)) return;
    const int c = g.index(x, y);
    if (stamp_[static_cast<std::size_t>(c)] != generation_) {
      stamp_[static_cast<std::size_t>(c)] = generation_;
      cells_.push_back(c);
    }
  }
}

void SafeZone::gateways(const OccupancyGrid& grid, std::vector<int>& out) const {
  const GridGeometry& g = grid.geometry();
  const std::uint8_t* st = grid.states().data();
  constexpr std::array<int, 4> kDx = {1, -1, 0, 0}, kDy = {0, 0, 1, -1};
  auto open = [&](int x, int y) {
    return g.in_bounds(x, y) && !blocked(x, y) && st[g.index(x, y)] == static_cast<std::uint8_t>(CellState::kFree);
  };
  for (int c : cells_) {
    const int x = g.cell_x(c), y = g.cell_y(c);
    if (!open(x, y)) continue;
    bool border = false, all_open = true;
    for (int k = 0; k < 4; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      border = border || !g.in_bounds(nx, ny) || !contains(g.index(nx, ny));
      all_open = all_open && open(nx, ny);
    }
    if (border && all_open) out.push_back(c);
  }
}

std::vector<CellCluster> cluster_cells(const GridGeometry& g, const std::vector<int>& cells, int min_size,
                                       std::vector<std::uint32_t>& scratch, std::uint32_t& generation) {
  // stamp == member: a cell of the set not yet visited; member + 1: visited
  next_generation(scratch, generation, g.size());
  const std::uint32_t member = generation;
  next_generation(scratch, generation, g.size());
  const std::uint32_t visited = generation;
  for (int c : cells) scratch[static_cast<std::size_t>(c)] = member;
  std::vector<CellCluster> clusters;
  std::vector<int> stack;
  for (int seed : cells) {
    if (scratch[static_cast<std::size_t>(seed)] != member) continue;
    CellCluster cluster;
    stack.assign(1, seed);
    scratch[static_cast<std::size_t>(seed)] = visited;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      cluster.cells.push_back(c);
      const int x = g.cell_x(c), y = g.cell_y(c);
      for (int ny = y - 1; ny <= y + 1; ++ny)
        for (int nx = x - 1; nx <= x + 1; ++nx) {
          if (!g.in_bounds(nx, ny)) continue;
          const int n = g.index(nx, ny);
          if (scratch[static_cast<std::size_t>(n)] != member) continue;
          scratch[static_cast<std::size_t>(n)] = visited;
          stack.push_back(n);
        }
    }
    if (static_cast<int>(cluster.cells.size()) < min_size) continue;
    cluster.representative = cluster.cells[cluster.cells.size() / 2];
    clusters.push_back(std::move(cluster));
  }
  return clusters;
}

}  // namespace explora

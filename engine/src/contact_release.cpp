#include "contact_release.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "explora/frontier.h"

namespace explora {

namespace {

// one byte per cell: 1 where some robot's search in `grid` reaches the cell
std::vector<std::uint8_t> reached_by_any(const OccupancyGrid& grid, const std::vector<Pose2>& robots, double clearance,
                                         const PathCostConfig& path_cost) {
  const GridGeometry& g = grid.geometry();
  std::vector<std::uint8_t> reached(static_cast<std::size_t>(g.size()), 0);
  CostMap map;
  map.set_clearance(clearance);
  for (const Pose2& p : robots) {
    const int start = g.clamped_index_at(p.x, p.y);
    if (reached[static_cast<std::size_t>(start)]) continue;  // a teammate's search covers it
    map.compute(grid, start, path_cost);
    for (int c = 0; c < g.size(); ++c)
      if (map.reachable(c)) reached[static_cast<std::size_t>(c)] = 1;
  }
  return reached;
}

// calls f(index) for each cell of the grid within `reach` cells (Chebyshev) of `cell`, until f
// returns true; whether one did
template <class F> bool any_within(const GridGeometry& g, int cell, int reach, F f) {
  const int x = g.cell_x(cell), y = g.cell_y(cell);
  for (int ny = std::max(0, y - reach); ny <= std::min(g.height - 1, y + reach); ++ny)
    for (int nx = std::max(0, x - reach); nx <= std::min(g.width - 1, x + reach); ++nx)
      if (f(g.index(nx, ny))) return true;
  return false;
}

}  // namespace

std::vector<int> contacts_hiding_frontiers(const OccupancyGrid& grid, const std::vector<int>& disputed,
                                           const std::vector<Pose2>& robots, double clearance,
                                           const PathCostConfig& path_cost, double min_share) {
  std::vector<int> release;
  if (disputed.empty() || robots.empty()) return release;
  OccupancyGrid opened = grid;
  opened.release_contacts(disputed);
  const std::vector<std::uint8_t> before = reached_by_any(grid, robots, clearance, path_cost);
  const std::vector<std::uint8_t> after = reached_by_any(opened, robots, clearance, path_cost);
  const GridGeometry& g = grid.geometry();
  long reached_before = 0;
  for (int c = 0; c < g.size(); ++c) reached_before += before[static_cast<std::size_t>(c)] && grid.state(c) == CellState::kFree;
  const auto newly = [&](int c) {
    const auto i = static_cast<std::size_t>(c);
    return after[i] && !before[i] && opened.state(c) == CellState::kFree;
  };
  // the cells within reach of a disputed mark: a region counts only what lies beyond them (a
  // strip along a wall that its marks kept cramped is no room behind a door)
  const int reach = static_cast<int>(std::ceil(clearance / g.resolution)) + 1;
  std::vector<std::uint8_t> near_mark(static_cast<std::size_t>(g.size()), 0);
  for (const int d : disputed)
    any_within(g, d, reach, [&](int c) {
      near_mark[static_cast<std::size_t>(c)] = 1;
      return false;
    });
  // the planners' frontier (explora/frontier.h) of the grid with the marks released
  std::vector<std::uint8_t> frontier_cell(near_mark.size(), 0);
  for (const int c : find_frontier_cells(opened)) frontier_cell[static_cast<std::size_t>(c)] = 1;
  // the regions newly reached, each flood-filled once; a region worth it marks the disputed cells
  // within reach of it
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(g.size()), 0), chosen(seen.size(), 0);
  std::vector<int> region, stack;
  for (int c0 = 0; c0 < g.size(); ++c0) {
    if (seen[static_cast<std::size_t>(c0)] || !newly(c0)) continue;
    region.clear();
    stack.assign(1, c0);
    seen[static_cast<std::size_t>(c0)] = 1;
    bool frontier = false;
    int beyond = 0;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      region.push_back(c);
      if (!near_mark[static_cast<std::size_t>(c)]) {
        ++beyond;
        frontier = frontier || frontier_cell[static_cast<std::size_t>(c)] != 0;
      }
      const int x = g.cell_x(c), y = g.cell_y(c);
      const int dx[] = {1, -1, 0, 0}, dy[] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        const int nx = x + dx[k], ny = y + dy[k];
        if (nx < 0 || ny < 0 || nx >= g.width || ny >= g.height) continue;
        const int n = g.index(nx, ny);
        if (!seen[static_cast<std::size_t>(n)] && newly(n)) {
          seen[static_cast<std::size_t>(n)] = 1;
          stack.push_back(n);
        }
      }
    }
    if (!frontier || static_cast<double>(beyond) < min_share * static_cast<double>(reached_before)) continue;
    for (const int c : region) chosen[static_cast<std::size_t>(c)] = 1;
  }
  for (const int d : disputed)
    if (any_within(g, d, reach, [&](int c) { return chosen[static_cast<std::size_t>(c)] != 0; })) release.push_back(d);
  return release;
}

}  // namespace explora

// Frontier cells and their 8-connected clusters (reference 1.6 / 2.0).
#include "explora/frontier.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace explora {

namespace {

// neighbour order used everywhere here: increasing index offset
constexpr std::array<int, 8> kNeighbourDx = {-1, 0, 1, -1, 1, -1, 0, 1};
constexpr std::array<int, 8> kNeighbourDy = {-1, -1, -1, 0, 0, 1, 1, 1};

}  // namespace

std::vector<int> find_frontier_cells(const OccupancyGrid& grid) {
  return find_frontier_cells(grid.geometry(), grid.states());
}

std::vector<int> find_frontier_cells(const GridGeometry& g, const std::vector<std::uint8_t>& states) {
  const int w = g.width, h = g.height;
  const std::uint8_t* s = states.data();
  // separable 3x3 OR of one bit per state (1 unknown, 2 free, 4 occupied): a row pass, then a
  // column pass over three rows; cells outside the grid add no bit
  thread_local std::vector<std::uint8_t> row_bits;
  row_bits.resize(static_cast<std::size_t>(g.size()));
  std::uint8_t* r = row_bits.data();
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* in = s + static_cast<std::ptrdiff_t>(y) * w;
    std::uint8_t* out = r + static_cast<std::ptrdiff_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      const auto left = x > 0 ? static_cast<std::uint8_t>(1u << in[x - 1]) : std::uint8_t{0};
      const auto right = x + 1 < w ? static_cast<std::uint8_t>(1u << in[x + 1]) : std::uint8_t{0};
      out[x] = static_cast<std::uint8_t>(left | (1u << in[x]) | right);
    }
  }
  static_assert(kUnknownCell == 0 && kFreeCell == 1 && kOccupiedCell == 2);
  std::vector<int> out;
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* mid = r + static_cast<std::ptrdiff_t>(y) * w;
    const std::uint8_t* below = y > 0 ? mid - w : nullptr;
    const std::uint8_t* above = y + 1 < h ? mid + w : nullptr;
    const std::uint8_t* st = s + static_cast<std::ptrdiff_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      if (st[x] != kFreeCell) continue;
      const unsigned bits = mid[x] | (below ? below[x] : 0u) | (above ? above[x] : 0u);
      if ((bits & 1u) && !(bits & 4u)) out.push_back(y * w + x);
    }
  }
  return out;
}

std::vector<FrontierCluster> cluster_frontiers(const OccupancyGrid& grid, const std::vector<int>& cells,
                                               int min_size) {
  const GridGeometry& g = grid.geometry();
  // 1 = frontier not yet visited, 2 = visited
  std::vector<std::uint8_t> mark(static_cast<std::size_t>(g.size()), 0);
  for (const int c : cells) mark[static_cast<std::size_t>(c)] = 1;

  std::vector<int> seeds = cells;
  if (!std::is_sorted(seeds.begin(), seeds.end())) std::sort(seeds.begin(), seeds.end());

  std::vector<FrontierCluster> clusters;
  std::vector<int> stack;
  std::vector<int> visit;
  for (const int seed : seeds) {
    if (mark[static_cast<std::size_t>(seed)] != 1) continue;
    // iterative depth-first search; seeds in increasing order make the clusters come out
    // ordered by their smallest cell
    visit.clear();
    stack.clear();
    stack.push_back(seed);
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      if (mark[static_cast<std::size_t>(c)] != 1) continue;
      mark[static_cast<std::size_t>(c)] = 2;
      visit.push_back(c);
      const int x = g.cell_x(c), y = g.cell_y(c);
      // pushed in reverse so the first neighbour in kNeighbourDx/kNeighbourDy order is visited first
      for (int k = 7; k >= 0; --k) {
        const int nx = x + kNeighbourDx[static_cast<std::size_t>(k)], ny = y + kNeighbourDy[static_cast<std::size_t>(k)];
        if (!g.in_bounds(nx, ny)) continue;
        const int n = g.index(nx, ny);
        if (mark[static_cast<std::size_t>(n)] == 1) stack.push_back(n);
      }
    }
    if (static_cast<int>(visit.size()) < min_size) continue;
    FrontierCluster cluster;
    cluster.cells = visit;
    cluster.representative = visit[visit.size() / 2];
    clusters.push_back(std::move(cluster));
  }
  return clusters;
}

void FrontierBlacklist::add(const GridGeometry& g, int cell, double radius_cells) {
  if (cell < 0 || cell >= g.size()) return;
  mask_.resize(static_cast<std::size_t>(g.size()), 0);
  const int cx = g.cell_x(cell), cy = g.cell_y(cell);
  const int reach = static_cast<int>(std::floor(radius_cells));
  for (int y = cy - reach; y <= cy + reach; ++y)
    for (int x = cx - reach; x <= cx + reach; ++x)
      if (g.in_bounds(x, y) && std::hypot(x - cx, y - cy) <= radius_cells)
        mask_[static_cast<std::size_t>(g.index(x, y))] = 1;
  ++places_;
}

void FrontierBlacklist::remove_from(std::vector<int>& cells) const {
  if (places_ == 0) return;
  std::erase_if(cells, [&](int c) { return contains(c); });
}

}  // namespace explora

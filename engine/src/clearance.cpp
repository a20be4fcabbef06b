// Cramped cells and goals moved out of them (explora/clearance.h).
#include "explora/clearance.h"

#include <algorithm>
#include <cmath>

namespace explora {

void find_cramped_cells(const OccupancyGrid& grid, double radius, std::vector<std::uint8_t>& cramped) {
  const GridGeometry& g = grid.geometry();
  cramped.assign(static_cast<std::size_t>(g.size()), 0);
  update_cramped_cells(grid, radius, CellRect{0, 0, g.width - 1, g.height - 1}, cramped);
}

void update_cramped_cells(const OccupancyGrid& grid, double radius, const CellRect& changed,
                          std::vector<std::uint8_t>& cramped) {
  const GridGeometry& g = grid.geometry();
  const int w = g.width, h = g.height;
  if (radius <= 0.0 || g.size() == 0 || changed.empty()) return;
  const double r = radius / g.resolution;                    // in cells
  const double r2 = r * r - 1e-9;                             // nearer than: at exactly r a cell is not cramped
  int reach = 0;  // rows of the disc above and below the cell
  while ((reach + 1) * (reach + 1) < r2) ++reach;
  // per disc row dy, the half width of the cells strictly nearer than r
  std::vector<int> half(static_cast<std::size_t>(2 * reach + 1), -1);
  int widest = 0;
  for (int dy = -reach; dy <= reach; ++dy) {
    int hx = -1;
    while ((hx + 1) * (hx + 1) + dy * dy < r2) ++hx;
    half[static_cast<std::size_t>(dy + reach)] = hx;
    widest = std::max(widest, hx);
  }
  // the cells whose disc holds a changed cell
  const CellRect a{std::max(0, changed.x0 - widest), std::max(0, changed.y0 - reach), std::min(w - 1, changed.x1 + widest),
                   std::min(h - 1, changed.y1 + reach)};
  if (a.empty()) return;
  // the rows and columns the region's discs read: per-row prefix counts of occupied cells over
  // them, row_sum[(y - by0) * (bw + 1) + (x - bx0)] = occupied among [bx0, x)
  const int bx0 = std::max(0, a.x0 - widest), bx1 = std::min(w - 1, a.x1 + widest);
  const int by0 = std::max(0, a.y0 - reach), by1 = std::min(h - 1, a.y1 + reach);
  const int bw = bx1 - bx0 + 1;
  thread_local std::vector<std::int32_t> row_sum;
  row_sum.assign(static_cast<std::size_t>(by1 - by0 + 1) * static_cast<std::size_t>(bw + 1), 0);
  const std::uint8_t* st = grid.states().data();
  for (int y = by0; y <= by1; ++y) {
    std::int32_t* row = row_sum.data() + static_cast<std::size_t>(y - by0) * static_cast<std::size_t>(bw + 1);
    const std::uint8_t* cells = st + static_cast<std::size_t>(y) * w + bx0;
    for (int x = 0; x < bw; ++x) row[x + 1] = row[x] + (cells[x] == kOccupiedCell ? 1 : 0);
  }
  for (int y = a.y0; y <= a.y1; ++y)
    for (int x = a.x0; x <= a.x1; ++x) {
      bool near = false;
      for (int dy = -reach; dy <= reach && !near; ++dy) {
        const int yy = y + dy, hx = half[static_cast<std::size_t>(dy + reach)];
        if (yy < 0 || yy >= h || hx < 0) continue;
        const int x0 = std::max(0, x - hx) - bx0, x1 = std::min(w - 1, x + hx) - bx0;
        const std::int32_t* row = row_sum.data() + static_cast<std::size_t>(yy - by0) * static_cast<std::size_t>(bw + 1);
        near = row[x1 + 1] - row[x0] > 0;
      }
      cramped[static_cast<std::size_t>(y * w + x)] = near ? 1 : 0;
    }
}

bool is_cramped(const OccupancyGrid& grid, int cell, double radius) {
  if (radius <= 0.0) return false;
  const GridGeometry& g = grid.geometry();
  const std::uint8_t* st = grid.states().data();
  const double r = radius / g.resolution, r2 = r * r - 1e-9;
  const int reach = static_cast<int>(std::ceil(r));
  const int cx = g.cell_x(cell), cy = g.cell_y(cell);
  for (int dy = -reach; dy <= reach; ++dy)
    for (int dx = -reach; dx <= reach; ++dx)
      if (dx * dx + dy * dy < r2 && g.in_bounds(cx + dx, cy + dy) && st[g.index(cx + dx, cy + dy)] == kOccupiedCell)
        return true;
  return false;
}

namespace {

// is_cramped, remembered per cell over one call of move_goals_out_of_cramped: the searches of a
// cluster's cells overlap
class CrampedMemo {
 public:
  CrampedMemo(const OccupancyGrid& grid, double radius) : grid_(grid), radius_(radius) {}
  bool operator()(int cell) {
    if (memo_.empty()) memo_.assign(static_cast<std::size_t>(grid_.geometry().size()), kUnknown);
    std::uint8_t& m = memo_[static_cast<std::size_t>(cell)];
    if (m == kUnknown) m = is_cramped(grid_, cell, radius_) ? 1 : 0;
    return m == 1;
  }

 private:
  static constexpr std::uint8_t kUnknown = 2;
  const OccupancyGrid& grid_;
  double radius_;
  std::vector<std::uint8_t> memo_;
};

// The nearest free cell to `from` that is not cramped, within sqrt(limit2) cells and reached from
// it through free cells (ties: the smaller index); -1 when none. visited is all 0 on entry and exit.
int nearest_roomy_cell(const OccupancyGrid& grid, int from, CrampedMemo& cramped, double limit2, std::vector<int>& queue,
                       std::vector<std::uint8_t>& visited) {
  const GridGeometry& g = grid.geometry();
  const std::uint8_t* st = grid.states().data();
  const int fx = g.cell_x(from), fy = g.cell_y(from);
  int best = -1;
  double best_d2 = 0.0;
  queue.assign(1, from);
  visited[static_cast<std::size_t>(from)] = 1;
  for (std::size_t i = 0; i < queue.size(); ++i) {
    const int c = queue[i];
    const int x = g.cell_x(c), y = g.cell_y(c);
    const double d2 = static_cast<double>((x - fx) * (x - fx) + (y - fy) * (y - fy));
    if ((best < 0 || d2 < best_d2 || (d2 == best_d2 && c < best)) && !cramped(c)) {
      best = c;
      best_d2 = d2;
    }
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if ((dx == 0 && dy == 0) || !g.in_bounds(nx, ny)) continue;
        const int n = g.index(nx, ny);
        if (visited[static_cast<std::size_t>(n)] != 0 || st[n] != kFreeCell) continue;
        if (static_cast<double>((nx - fx) * (nx - fx) + (ny - fy) * (ny - fy)) > limit2) continue;
        visited[static_cast<std::size_t>(n)] = 1;
        queue.push_back(n);
      }
  }
  for (const int c : queue) visited[static_cast<std::size_t>(c)] = 0;
  return best;
}

}  // namespace

void move_goals_out_of_cramped(const OccupancyGrid& grid, double radius, double max_shift_cells,
                               std::vector<FrontierCluster>& clusters) {
  if (radius <= 0.0) return;
  const GridGeometry& g = grid.geometry();
  const double limit2 = max_shift_cells * max_shift_cells;
  std::vector<int> queue, order;
  std::vector<std::uint8_t> visited;  // sized at the first cramped goal
  CrampedMemo cramped(grid, radius);
  for (FrontierCluster& cluster : clusters) {
    const int middle = cluster.representative;
    if (middle < 0 || !is_cramped(grid, middle, radius)) continue;
    visited.resize(static_cast<std::size_t>(g.size()), 0);
    // first near the middle cell; else the cluster's own cell nearest the middle in visiting
    // order that is not cramped; else near the other cells, in that order (a long frontier whose
    // middle lies along a wall may reach into open space elsewhere)
    int goal = nearest_roomy_cell(grid, middle, cramped, limit2, queue, visited);
    if (goal < 0) {
      const int n = static_cast<int>(cluster.cells.size()), mid = n / 2;
      order.clear();
      for (int k = 1; mid - k >= 0 || mid + k < n; ++k) {
        if (mid - k >= 0) order.push_back(cluster.cells[static_cast<std::size_t>(mid - k)]);
        if (mid + k < n) order.push_back(cluster.cells[static_cast<std::size_t>(mid + k)]);
      }
      for (const int c : order)
        if (!cramped(c)) {
          goal = c;
          break;
        }
      for (std::size_t k = 0; goal < 0 && k < order.size(); ++k)
        goal = nearest_roomy_cell(grid, order[k], cramped, limit2, queue, visited);
    }
    if (goal >= 0) cluster.representative = goal;
  }
}

}  // namespace explora

// Dijkstra path costs over free cells with the original tool's proximity penalty (reference 2.0).
#include "explora/cost_map.h"

#include "explora/clearance.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

namespace explora {

namespace {


constexpr std::array<int, 8> kMoveDx = {1, -1, 0, 0, 1, -1, 1, -1};
constexpr std::array<int, 8> kMoveDy = {0, 0, 1, -1, 1, 1, -1, -1};

// summed-area table: sum[(y + 1) * (w + 1) + (x + 1)] = sum of v over cells [0, x] x [0, y]
template <class F> void build_sum(std::vector<std::int32_t>& sum, int w, int h, F value) {
  const int sw = w + 1;
  sum.assign(static_cast<std::size_t>(sw) * static_cast<std::size_t>(h + 1), 0);
  for (int y = 0; y < h; ++y) {
    std::int32_t row = 0;
    for (int x = 0; x < w; ++x) {
      row += value(y * w + x);
      sum[static_cast<std::size_t>((y + 1) * sw + x + 1)] = sum[static_cast<std::size_t>(y * sw + x + 1)] + row;
    }
  }
}

// sum over the clipped rectangle [x0, x1] x [y0, y1] (inclusive, already inside the grid)
std::int32_t box_sum(const std::vector<std::int32_t>& sum, int w, int x0, int y0, int x1, int y1) {
  const int sw = w + 1;
  return sum[static_cast<std::size_t>((y1 + 1) * sw + x1 + 1)] - sum[static_cast<std::size_t>(y0 * sw + x1 + 1)] -
         sum[static_cast<std::size_t>((y1 + 1) * sw + x0)] + sum[static_cast<std::size_t>(y0 * sw + x0)];
}

}  // namespace

void PathCostConfig::validate(Validator& check) const {
  check.ge("inflate_cells", inflate_cells, 0);
  check.gt("straight_cost", straight_cost, 0.0);
  check.gt("diagonal_cost", diagonal_cost, 0.0);
  check.ge("proximity_weight", proximity_weight, 0.0);
  check.ge("inflated_cost", inflated_cost, 0.0);
}

void CostMap::compute_penalties(const OccupancyGrid& grid, const PathCostConfig& config) {
  const GridGeometry& g = grid.geometry();
  const int w = g.width, h = g.height, r = config.inflate_cells;
  const std::uint8_t* pct = grid.percents().data();
  const std::uint8_t* st = grid.states().data();
  build_sum(percent_sum_, w, h, [pct](int c) { return static_cast<std::int32_t>(pct[c]); });
  build_sum(occupied_sum_, w, h, [st](int c) { return static_cast<std::int32_t>(st[c] == kOccupiedCell); });

  const int area = (2 * r + 1) * (2 * r + 1);
  const double weight = config.proximity_weight / area;
  penalty_.resize(static_cast<std::size_t>(g.size()));
  for (int y = 0; y < h; ++y) {
    const int y0 = std::max(0, y - r), y1 = std::min(h - 1, y + r);
    for (int x = 0; x < w; ++x) {
      const int x0 = std::max(0, x - r), x1 = std::min(w - 1, x + r);
      // cells outside the grid count as occupied (percent 100)
      const int outside = area - (x1 - x0 + 1) * (y1 - y0 + 1);
      const std::int32_t percent_sum = box_sum(percent_sum_, w, x0, y0, x1, y1) + 100 * outside;
      const bool near_obstacle = outside > 0 || box_sum(occupied_sum_, w, x0, y0, x1, y1) > 0;
      penalty_[static_cast<std::size_t>(y * w + x)] =
          static_cast<float>(weight * percent_sum + (near_obstacle ? config.inflated_cost : 0.0));
    }
  }
}

void CostMap::compute(const OccupancyGrid& grid, int start, const PathCostConfig& config,
                      const std::vector<std::uint8_t>& targets, int stop_after) {
  const GridGeometry& g = grid.geometry();
  const int n = g.size();
  assert(start >= 0 && start < n);
  assert(targets.empty() || static_cast<int>(targets.size()) == n);

  start_ = start;
  compute_penalties(grid, config);
  find_cramped_cells(grid, clearance_, cramped_);

  int need = 0;  // marked targets to settle before stopping; 0 = run to exhaustion
  if (!targets.empty()) {
    const int marked = static_cast<int>(std::count_if(targets.begin(), targets.end(), [](std::uint8_t t) { return t != 0; }));
    need = stop_after <= 0 ? marked : std::min(stop_after, marked);
  }
  search(grid, config, targets, need, -1.0);
  // no target at all: the robot may stand in a roomy cell among cramped ones (a pocket of a tight
  // passage, or a room whose door the grid has narrowed since); the cells within twice the
  // clearance of the start are then open to it whatever their clearance, so it is planned out
  if (clearance_ > 0.0 && need > 0 && settled_targets_.empty()) {
    const double reach = 2.0 * clearance_ / g.resolution;
    search(grid, config, targets, need, reach * reach);
  }
}

void CostMap::search(const OccupancyGrid& grid, const PathCostConfig& config, const std::vector<std::uint8_t>& targets,
                     int need, double start_reach2) {
  const GridGeometry& g = grid.geometry();
  const int n = g.size(), w = g.width, start = start_;
  const int sx = start % w, sy = start / w;
  cost_.assign(static_cast<std::size_t>(n), kUnreachable);
  parent_.assign(static_cast<std::size_t>(n), -1);
  settled_targets_.clear();
  const std::uint8_t* cramped = cramped_.data();

  const std::uint8_t* st = grid.states().data();
  std::array<double, 8> step{};
  for (int k = 0; k < 8; ++k) step[static_cast<std::size_t>(k)] = k < 4 ? config.straight_cost : config.diagonal_cost;

  // bucket queue: a bucket spans the cheapest step, so no cell of the bucket being settled can
  // improve another one of it; sorting the bucket then settles cells in exact (cost, index)
  // order, as a binary heap would, at a fraction of the cost
  const double width = std::min(config.straight_cost, config.diagonal_cost);
  const double max_penalty = penalty_.empty() ? 0.0 : *std::max_element(penalty_.begin(), penalty_.end());
  const double max_step = std::max(config.straight_cost, config.diagonal_cost) + max_penalty;
  const double inv_width = 1.0 / width;
  const auto ring = static_cast<std::size_t>(std::ceil(max_step / width)) + 3;
  if (buckets_.size() < ring) buckets_.resize(ring);
  cost_[static_cast<std::size_t>(start)] = 0.0;
  buckets_[0].emplace_back(0.0, start);
  std::size_t pending = 1;  // entries in the ring
  bool stopped = false;
  std::size_t current = 0;  // absolute bucket number
  for (; pending > 0 && !stopped; ++current) {
    auto& bucket = buckets_[current % ring];
    if (bucket.empty()) continue;
    // stale entries (a cheaper one came later) stay stale: drop them before sorting
    const std::size_t before = bucket.size();
    bucket.erase(std::remove_if(bucket.begin(), bucket.end(),
                                [this](const std::pair<double, int>& e) { return e.first != cost_[static_cast<std::size_t>(e.second)]; }),
                 bucket.end());
    pending -= before - bucket.size();
    std::sort(bucket.begin(), bucket.end());
    std::size_t i = 0;
    for (; i < bucket.size(); ++i) {
      const auto [d, c] = bucket[i];
      if (need > 0 && targets[static_cast<std::size_t>(c)] != 0) {
        settled_targets_.push_back(c);
        if (static_cast<int>(settled_targets_.size()) >= need) {
          stopped = true;
          break;
        }
      }
      const int x = c % w, y = c / w;
      for (int k = 0; k < 8; ++k) {
        const int dx = kMoveDx[static_cast<std::size_t>(k)], dy = kMoveDy[static_cast<std::size_t>(k)];
        const int nx = x + dx, ny = y + dy;
        if (!g.in_bounds(nx, ny)) continue;
        const int m = ny * w + nx;
        if (st[m] != kFreeCell) continue;
        // a cramped cell only from a cramped one (or near the start, see compute): out of a tight
        // place, never into one
        if (cramped[m] != 0 && cramped[c] == 0 &&
            static_cast<double>((nx - sx) * (nx - sx) + (ny - sy) * (ny - sy)) > start_reach2) continue;
        // no corner cutting between two blocked orthogonal neighbours
        if (k >= 4 && st[y * w + nx] != kFreeCell && st[ny * w + x] != kFreeCell) continue;
        const double nd = d + step[static_cast<std::size_t>(k)] + penalty_[static_cast<std::size_t>(m)];
        if (nd < cost_[static_cast<std::size_t>(m)]) {
          cost_[static_cast<std::size_t>(m)] = nd;
          parent_[static_cast<std::size_t>(m)] = c;
          // at least the next bucket, whatever the rounding of the division
          const auto b = std::max(static_cast<std::size_t>(nd * inv_width), current + 1);
          buckets_[b % ring].emplace_back(nd, m);
          ++pending;
        }
      }
    }
    if (stopped) {
      // tentative costs of unsettled cells are not final: report them unreachable
      auto forget = [this](const std::pair<double, int>& e) {
        if (e.first == cost_[static_cast<std::size_t>(e.second)]) {
          cost_[static_cast<std::size_t>(e.second)] = kUnreachable;
          parent_[static_cast<std::size_t>(e.second)] = -1;
        }
      };
      for (std::size_t j = i + 1; j < bucket.size(); ++j) forget(bucket[j]);
      for (std::size_t r = 0; r < ring; ++r)
        if (r != current % ring) std::for_each(buckets_[r].begin(), buckets_[r].end(), forget);
    }
    pending -= bucket.size();
    bucket.clear();
  }
  for (auto& bucket : buckets_) bucket.clear();
}

std::vector<int> CostMap::path_to(int goal) const {
  std::vector<int> path;
  if (goal < 0 || goal >= static_cast<int>(cost_.size()) || !reachable(goal)) return path;
  for (int c = goal; c != -1; c = parent_[static_cast<std::size_t>(c)]) path.push_back(c);
  std::reverse(path.begin(), path.end());
  return path;
}

double CostMap::max_target_cost() const {
  double best = 0.0;
  for (const int c : settled_targets_) {
    const double d = cost_[static_cast<std::size_t>(c)];
    if (d != kUnreachable) best = std::max(best, d);
  }
  return best;
}

}  // namespace explora

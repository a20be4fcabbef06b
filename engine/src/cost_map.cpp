// Dijkstra path costs over free cells with the original tool's proximity penalty (reference 2.0).
#include "explora/cost_map.h"

#include "explora/clearance.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <stdexcept>

namespace explora {

namespace {


constexpr std::array<int, 8> kMoveDx = {1, -1, 0, 0, 1, -1, 1, -1};
constexpr std::array<int, 8> kMoveDy = {0, 0, 1, -1, 1, 1, -1, -1};

// summed-area table over the block [bx0, bx0 + bw) x [by0, by0 + bh) of a grid w cells wide:
// sum[(y + 1) * (bw + 1) + (x + 1)] = sum of v over the block's cells [0, x] x [0, y]
template <class F> void build_sum(std::vector<std::int32_t>& sum, int w, int bx0, int by0, int bw, int bh, F value) {
  const int sw = bw + 1;
  sum.assign(static_cast<std::size_t>(sw) * static_cast<std::size_t>(bh + 1), 0);
  for (int y = 0; y < bh; ++y) {
    std::int32_t row = 0;
    const int base = (by0 + y) * w + bx0;
    for (int x = 0; x < bw; ++x) {
      row += value(base + x);
      sum[static_cast<std::size_t>((y + 1) * sw + x + 1)] = sum[static_cast<std::size_t>(y * sw + x + 1)] + row;
    }
  }
}

// sum over the rectangle [x0, x1] x [y0, y1] of block coordinates (inclusive, inside the block)
std::int32_t box_sum(const std::vector<std::int32_t>& sum, int bw, int x0, int y0, int x1, int y1) {
  const int sw = bw + 1;
  return sum[static_cast<std::size_t>((y1 + 1) * sw + x1 + 1)] - sum[static_cast<std::size_t>(y0 * sw + x1 + 1)] -
         sum[static_cast<std::size_t>((y1 + 1) * sw + x0)] + sum[static_cast<std::size_t>(y0 * sw + x0)];
}

}  // namespace

// The moves a search makes from a cell: onto a free neighbour, never into a closed cell, never
// from a roomy cell into a cramped one farther than sqrt(start_reach2) cells from the start (and
// it notes such a refusal within sqrt(watch_reach2)), no corner cutting between two blocked
// orthogonal neighbours. Shared by the Dijkstra search and the reachability check, so that both
// reach the same cells.
struct CostMap::MoveRules {
  const std::uint8_t* state;
  const std::uint8_t* closed;   // nullptr = none closed
  const std::uint8_t* cramped;
  int width, height, start_x, start_y;
  double start_reach2, watch_reach2;
  std::array<int, 8> offset;

  // calls visit(m, k) for each allowed move k from cell c to cell m, and sets `refused` where a
  // move into a cramped cell was refused within the watch radius. A neighbour m for which
  // skip(m) holds is passed over: skip may only name cells that visit would ignore and whose
  // move no rule would refuse.
  template <class Skip, class Visit> void for_each_move(int c, Skip&& skip, Visit&& visit, bool& refused) const {
    const int x = c % width, y = c / width;
    // away from the border every neighbour is inside
    const bool inner = x > 0 && y > 0 && x < width - 1 && y < height - 1;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kMoveDx[static_cast<std::size_t>(k)], ny = y + kMoveDy[static_cast<std::size_t>(k)];
      if (!inner && (nx < 0 || ny < 0 || nx >= width || ny >= height)) continue;
      const int m = c + offset[static_cast<std::size_t>(k)];
      if (skip(m)) continue;
      if (state[m] != kFreeCell) continue;
      if (closed && closed[m] != 0) continue;
      // a cramped cell only from a cramped one (or near the start, see compute): out of a tight
      // place, never into one
      if (cramped[m] != 0 && cramped[c] == 0) {
        const double d2 = static_cast<double>((nx - start_x) * (nx - start_x) + (ny - start_y) * (ny - start_y));
        if (d2 > start_reach2) {
          refused = refused || d2 <= watch_reach2;
          continue;
        }
      }
      if (k >= 4 && state[y * width + nx] != kFreeCell && state[ny * width + x] != kFreeCell) continue;
      visit(m, k);
    }
  }

  // calls visit(m, c, k) for each cramped, free, open cell m within sqrt(reach2) cells of the
  // start and each neighbour c (inside the grid) from which move k leads to m, until visit
  // returns true for that m: the moves from a roomy region into a cramped cell near the start
  template <class Visit> void for_each_entry_near_start(double reach2, Visit&& visit) const {
    const int r = static_cast<int>(std::floor(std::sqrt(reach2)));
    for (int y = std::max(0, start_y - r); y <= std::min(height - 1, start_y + r); ++y)
      for (int x = std::max(0, start_x - r); x <= std::min(width - 1, start_x + r); ++x) {
        const int m = y * width + x;
        if (cramped[m] == 0 || state[m] != kFreeCell || (closed && closed[m] != 0)) continue;
        if (static_cast<double>((x - start_x) * (x - start_x) + (y - start_y) * (y - start_y)) > reach2) continue;
        for (int k = 0; k < 8; ++k) {
          const int cx = x - kMoveDx[static_cast<std::size_t>(k)], cy = y - kMoveDy[static_cast<std::size_t>(k)];
          if (cx >= 0 && cy >= 0 && cx < width && cy < height && visit(m, cy * width + cx, k)) break;
        }
      }
  }
};

void PathCostConfig::validate(Validator& check) const {
  check.ge("inflate_cells", inflate_cells, 0);
  check.gt("straight_cost", straight_cost, 0.0);
  check.gt("diagonal_cost", diagonal_cost, 0.0);
  check.ge("proximity_weight", proximity_weight, 0.0);
  check.ge("inflated_cost", inflated_cost, 0.0);
}

void CostMap::update_penalties(const OccupancyGrid& grid, const PathCostConfig& config, const CellRect& changed) {
  const GridGeometry& g = grid.geometry();
  const int w = g.width, h = g.height, r = config.inflate_cells;
  // the cells whose window holds a changed cell, and the block their windows read
  const CellRect a{std::max(0, changed.x0 - r), std::max(0, changed.y0 - r), std::min(w - 1, changed.x1 + r),
                   std::min(h - 1, changed.y1 + r)};
  if (a.empty()) return;
  const int bx0 = std::max(0, a.x0 - r), by0 = std::max(0, a.y0 - r);
  const int bw = std::min(w - 1, a.x1 + r) - bx0 + 1, bh = std::min(h - 1, a.y1 + r) - by0 + 1;
  const std::uint8_t* pct = grid.percents().data();
  const std::uint8_t* st = grid.states().data();
  build_sum(percent_sum_, w, bx0, by0, bw, bh, [pct](int c) { return static_cast<std::int32_t>(pct[c]); });
  build_sum(occupied_sum_, w, bx0, by0, bw, bh, [st](int c) { return static_cast<std::int32_t>(st[c] == kOccupiedCell); });

  const int area = (2 * r + 1) * (2 * r + 1);
  const double weight = config.proximity_weight / area;
  for (int y = a.y0; y <= a.y1; ++y) {
    const int y0 = std::max(0, y - r), y1 = std::min(h - 1, y + r);
    for (int x = a.x0; x <= a.x1; ++x) {
      const int x0 = std::max(0, x - r), x1 = std::min(w - 1, x + r);
      // cells outside the grid count as occupied (percent 100)
      const int outside = area - (x1 - x0 + 1) * (y1 - y0 + 1);
      const std::int32_t percent_sum = box_sum(percent_sum_, bw, x0 - bx0, y0 - by0, x1 - bx0, y1 - by0) + 100 * outside;
      const bool near_obstacle = outside > 0 || box_sum(occupied_sum_, bw, x0 - bx0, y0 - by0, x1 - bx0, y1 - by0) > 0;
      penalty_[static_cast<std::size_t>(y * w + x)] =
          static_cast<float>(weight * percent_sum + (near_obstacle ? config.inflated_cost : 0.0));
    }
  }
}

bool CostMap::derived_with_terms(const GridGeometry& geometry, const PathCostConfig& config) const {
  return derived_stamp_ != 0 && derived_geometry_ == geometry && derived_inflate_cells_ == config.inflate_cells &&
         derived_proximity_weight_ == config.proximity_weight && derived_inflated_cost_ == config.inflated_cost &&
         derived_clearance_ == clearance_;
}

bool CostMap::derived_for(const OccupancyGrid& grid, const PathCostConfig& config) const {
  return derived_stamp_ == grid.stamp() && derived_with_terms(grid.geometry(), config);
}

void CostMap::refresh_derived(const OccupancyGrid& grid, const PathCostConfig& config) {
  if (derived_source_ != nullptr) {
    if (derived_source_->clearance_ != clearance_ || !derived_source_->derived_for(grid, config))
      throw std::logic_error("CostMap: the cost map whose derived cells it shares was not prepared for this grid and terms");
    return;
  }
  if (derived_for(grid, config)) return;  // nothing changed since
  const GridGeometry& g = grid.geometry();
  const CellRect whole{0, 0, g.width - 1, g.height - 1};
  const bool same_terms = derived_with_terms(g, config);
  changes_.clear();
  // where the grid says what changed since the maps were derived, only the cells near that;
  // else (another grid, other terms, a change log that does not reach back) all of them
  if (!same_terms || !grid.changes_since(derived_stamp_, changes_)) changes_.assign(1, whole);
  // the scans of one robot in successive steps overlap: join two rectangles where their union
  // costs no more work than both, each counted with the margin its windows read
  const int margin = 2 * std::max(config.inflate_cells, static_cast<int>(std::ceil(clearance_ / g.resolution)));
  auto work = [margin](const CellRect& c) {
    return static_cast<long>(c.x1 - c.x0 + 1 + margin) * static_cast<long>(c.y1 - c.y0 + 1 + margin);
  };
  for (std::size_t i = 0; i < changes_.size(); ++i)
    for (std::size_t j = i + 1; j < changes_.size(); ++j) {
      const CellRect a = changes_[i], b = changes_[j];
      const CellRect u{std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
      if (work(u) > work(a) + work(b)) continue;
      changes_[i] = u;
      changes_.erase(changes_.begin() + static_cast<std::ptrdiff_t>(j));
      j = i;  // the grown rectangle may now join ones already passed
    }
  long area = 0;
  for (const CellRect& c : changes_) area += c.area();
  if (area >= whole.area()) changes_.assign(1, whole);
  if (changes_.size() == 1 && changes_.front() == whole) {
    penalty_.resize(static_cast<std::size_t>(g.size()));
    cramped_.assign(static_cast<std::size_t>(g.size()), 0);
  }
  for (const CellRect& c : changes_) {
    update_penalties(grid, config, c);
    update_cramped_cells(grid, clearance_, c, cramped_);
  }
  derived_stamp_ = grid.stamp();
  derived_geometry_ = g;
  derived_inflate_cells_ = config.inflate_cells;
  derived_proximity_weight_ = config.proximity_weight;
  derived_inflated_cost_ = config.inflated_cost;
  derived_clearance_ = clearance_;
}

void CostMap::compute(const OccupancyGrid& grid, int start, const PathCostConfig& config,
                      const std::vector<std::uint8_t>& targets, int stop_after) {
  const GridGeometry& g = grid.geometry();
  const int n = g.size();
  assert(start >= 0 && start < n);
  assert(targets.empty() || static_cast<int>(targets.size()) == n);

  start_ = start;
  refresh_derived(grid, config);

  int need = 0;  // marked targets to settle before stopping; 0 = run to exhaustion
  if (!targets.empty()) {
    const int marked = static_cast<int>(std::count_if(targets.begin(), targets.end(), [](std::uint8_t t) { return t != 0; }));
    need = stop_after <= 0 ? marked : std::min(stop_after, marked);
  }
  // no target at all: the robot may stand in a roomy cell among cramped ones (a pocket of a tight
  // passage, or a room whose door the grid has narrowed since); the cells within twice the
  // clearance of the start are then open to it whatever their clearance, so it is planned out.
  // That second search differs from the first only where the first turned away from a cramped
  // cell that near the start, so it runs only then.
  const double reach = 2.0 * clearance_ / g.resolution;
  deferred_ = false;
  if (need > 0 && check_reachability_) {
    // a search that settles no target runs to exhaustion, over every cell it can reach: on a big
    // floor that is the costliest search there is, and the robots that wait for a frontier run
    // one at every replanning. Whether any target can be reached does not depend on the costs, so
    // a plain flood fill of the same moves answers it first, at a fraction of the cost.
    if (!reaches_a_target(grid, targets, reach * reach)) {
      // none: the costs of the cells it reaches are computed only if someone asks for one (see
      // cost()); every other cell, every target among them, is unreachable now
      clear_costs(n);
      deferred_ = true;
      deferred_grid_ = &grid;
      deferred_closed_ = closed_;
      deferred_stamp_ = grid.stamp();
      deferred_config_ = config;
      deferred_reach2_ = reach * reach;
      return;
    }
  }
  search(grid, config, targets, need, -1.0, reach * reach);
  if (clearance_ > 0.0 && need > 0 && settled_targets_.empty() && refused_near_start_)
    search(grid, config, targets, need, reach * reach, -1.0);
}

void CostMap::clear_costs(int cells) {
  // reset only the cells the last search reached: on a big grid a search reaches a small part
  if (cost_.size() != static_cast<std::size_t>(cells)) {
    cost_.assign(static_cast<std::size_t>(cells), kUnreachable);
    parent_.assign(static_cast<std::size_t>(cells), -1);
  } else {
    for (const int c : reached_) {
      cost_[static_cast<std::size_t>(c)] = kUnreachable;
      parent_[static_cast<std::size_t>(c)] = -1;
    }
  }
  reached_.clear();
  settled_targets_.clear();
}

void CostMap::run_deferred() {
  deferred_ = false;
  if (deferred_grid_->stamp() != deferred_stamp_)
    throw std::logic_error("CostMap: a cost was asked for after the grid of the search changed");
  // no target is reachable, so the searches run to exhaustion whatever the targets; the second
  // one (cramped cells near the start opened) where the first turned away from one; both with
  // the closed cells of compute(), whatever set_closed() said since
  const std::vector<std::uint8_t>* const closed = closed_;
  closed_ = deferred_closed_;
  search(*deferred_grid_, deferred_config_, {}, 0, -1.0, deferred_reach2_);
  if (clearance_ > 0.0 && refused_near_start_) search(*deferred_grid_, deferred_config_, {}, 0, deferred_reach2_, -1.0);
  closed_ = closed;
}

CostMap::MoveRules CostMap::move_rules(const OccupancyGrid& grid, double start_reach2, double watch_reach2) const {
  const GridGeometry& g = grid.geometry();
  const int n = g.size(), w = g.width;
  MoveRules rules{grid.states().data(),
                  closed_ && static_cast<int>(closed_->size()) == n && (*closed_)[static_cast<std::size_t>(start_)] == 0
                      ? closed_->data()
                      : nullptr,
                  cramped().data(),
                  w,
                  g.height,
                  start_ % w,
                  start_ / w,
                  start_reach2,
                  watch_reach2,
                  {}};
  for (int k = 0; k < 8; ++k)
    rules.offset[static_cast<std::size_t>(k)] = kMoveDy[static_cast<std::size_t>(k)] * w + kMoveDx[static_cast<std::size_t>(k)];
  return rules;
}

bool CostMap::reaches_a_target(const OccupancyGrid& grid, const std::vector<std::uint8_t>& targets, double reach2) {
  const GridGeometry& g = grid.geometry();
  const int n = g.size(), w = g.width;
  if (mark_.size() != static_cast<std::size_t>(n)) {
    mark_.assign(static_cast<std::size_t>(n), 0);
    fill_.clear();
    extension_.clear();
    fill_kept_ = false;
  }
  std::uint8_t* const mark = mark_.data();
  const std::uint8_t* const target = targets.data();
  for (const int c : extension_) mark[c] = 0;
  extension_.clear();

  // the first search's cells. From a roomy start they are its roomy region, the same for every
  // start in it: the robots that wait for a frontier replan in the same steps, in one region
  // mostly, so the last fill is kept and reused while grid, clearance and closed cells are the same
  const MoveRules first = move_rules(grid, -1.0, reach2);
  const bool roomy_start = cramped()[static_cast<std::size_t>(start_)] == 0;
  auto same_closed = [&] {
    return first.closed == nullptr ? !kept_closed_applied_
                                   : kept_closed_applied_ && std::equal(kept_closed_.begin(), kept_closed_.end(), first.closed);
  };
  bool refused = false;
  if (fill_kept_ && roomy_start && mark[start_] == 1 && kept_grid_ == &grid && kept_stamp_ == grid.stamp() &&
      kept_clearance_ == clearance_ && same_closed()) {
    for (const int c : fill_)
      if (target[c] != 0) return true;
    // what the fill would have refused from this start: a cramped cell within the watch radius
    // next to a cell of the region (all roomy)
    first.for_each_entry_near_start(reach2, [&](int, int c, int) { return refused = refused || mark[c] == 1; });
  } else {
    // unmark the last fill's cells only (a fill reaches a small part of a big grid)
    for (const int c : fill_) mark[c] = 0;
    fill_.clear();
    fill_kept_ = false;
    fill_.push_back(start_);
    mark[start_] = 1;
    for (std::size_t i = 0; i < fill_.size(); ++i) {
      const int c = fill_[i];
      if (target[c] != 0) return true;
      // most neighbours are marked already: a marked cell is free and open, so of the rules only
      // the refusal of a cramped cell can still apply to it, and that only from a roomy cell
      const bool roomy = first.cramped[c] == 0;
      first.for_each_move(
          c, [&](int m) { return mark[m] != 0 && (!roomy || first.cramped[m] == 0); },
          [&](int m, int) {
            if (mark[m] != 0) return;
            mark[m] = 1;
            fill_.push_back(m);
          },
          refused);
    }
    fill_kept_ = roomy_start;
    kept_grid_ = &grid;
    kept_stamp_ = grid.stamp();
    kept_clearance_ = clearance_;
    kept_closed_applied_ = first.closed != nullptr;
    if (kept_closed_applied_) kept_closed_.assign(first.closed, first.closed + n);
  }
  refused_near_start_ = refused;
  if (clearance_ <= 0.0 || !refused) return false;

  // the second search reaches the first one's cells and what the moves it adds lead to: from a
  // roomy cell of them into a cramped one within the reach of the start, and on from there
  const MoveRules second = move_rules(grid, reach2, -1.0);
  second.for_each_entry_near_start(reach2, [&](int m, int c, int k) {
    if (mark[m] != 0) return true;
    if (mark[c] != 1 || second.cramped[c] != 0) return false;
    // no corner cutting: the cells beside the diagonal move from c to m
    const int mx = m % w, my = m / w, cx = c % w, cy = c / w;
    if (k >= 4 && second.state[cy * w + mx] != kFreeCell && second.state[my * w + cx] != kFreeCell) return false;
    mark[m] = 2;
    extension_.push_back(m);
    return true;
  });
  bool ignored = false;
  for (std::size_t i = 0; i < extension_.size(); ++i) {
    const int c = extension_[i];
    if (target[c] != 0) return true;
    second.for_each_move(
        c, [mark](int m) { return mark[m] != 0; },
        [&](int m, int) {
          mark[m] = 2;
          extension_.push_back(m);
        },
        ignored);
  }
  return false;
}

void CostMap::search(const OccupancyGrid& grid, const PathCostConfig& config, const std::vector<std::uint8_t>& targets,
                     int need, double start_reach2, double watch_reach2) {
  clear_costs(grid.geometry().size());
  bool refused = false;
  // raw pointers: the arrays keep their size during the search, and the compiler need not reload
  // them after every push into a bucket
  double* const cost = cost_.data();
  int* const parent = parent_.data();
  const float* const penalty = penalties().data();
  const std::uint8_t* const target = targets.empty() ? nullptr : targets.data();
  const MoveRules rules = move_rules(grid, start_reach2, watch_reach2);

  std::array<double, 8> step{};
  for (int k = 0; k < 8; ++k) step[static_cast<std::size_t>(k)] = k < 4 ? config.straight_cost : config.diagonal_cost;

  // bucket queue: a bucket spans the cheapest step, so no cell of the bucket being settled can
  // improve another one of it; sorting the bucket then settles cells in exact (cost, index)
  // order, as a binary heap would, at a fraction of the cost
  const double width = std::min(config.straight_cost, config.diagonal_cost);
  // no penalty exceeds a window of percent 100 plus the inflated cost (the ring needs a bound only)
  const double max_penalty = config.proximity_weight * 100.0 + config.inflated_cost;
  const double max_step = std::max(config.straight_cost, config.diagonal_cost) + max_penalty;
  const double inv_width = 1.0 / width;
  const auto ring = static_cast<std::size_t>(std::ceil(max_step / width)) + 3;
  if (buckets_.size() < ring) buckets_.resize(ring);
  cost[start_] = 0.0;
  reached_.push_back(start_);
  buckets_[0].emplace_back(0.0, start_);
  if (settled_in_.size() != cost_.size()) settled_in_.assign(cost_.size(), 0);
  // read only for cells settled by this search, which wrote it
  std::size_t* const settled_in = settled_in_.data();
  std::size_t pending = 1;  // entries in the ring
  bool stopped = false;
  std::size_t current = 0;  // absolute bucket number
  // settles cell c at cost d: its moves, each to a cell of a later bucket. Where two cells of one
  // bucket give a neighbour the same cost, its parent is the one a heap would have settled first,
  // the smaller (cost, index), whatever order the bucket is settled in. Inlined into both loops
  // below: called, it cost as much as the sort it spares
  const auto settle = [&](double d, int c) __attribute__((always_inline)) {
    settled_in[c] = current;
    rules.for_each_move(c, [](int) { return false; }, [&](int m, int k) {
      const double nd = d + step[static_cast<std::size_t>(k)] + penalty[m];
      if (nd < cost[m]) {
        if (cost[m] == kUnreachable) reached_.push_back(m);
        cost[m] = nd;
        parent[m] = c;
        // at least the next bucket, whatever the rounding of the division
        const auto b = std::max(static_cast<std::size_t>(nd * inv_width), current + 1);
        buckets_[b % ring].emplace_back(nd, m);
        ++pending;
      } else if (nd == cost[m]) {
        const int p = parent[m];
        if (p >= 0 && settled_in[p] == current && (d < cost[p] || (d == cost[p] && c < p))) parent[m] = c;
      }
    }, refused);
  };
  std::vector<std::pair<double, int>>& bucket_targets = bucket_targets_;
  for (; pending > 0 && !stopped; ++current) {
    auto& bucket = buckets_[current % ring];
    if (bucket.empty()) continue;
    // stale entries (a cheaper one came later) stay stale: drop them first
    const std::size_t before = bucket.size();
    bucket.erase(std::remove_if(bucket.begin(), bucket.end(),
                                [cost](const std::pair<double, int>& e) { return e.first != cost[e.second]; }),
                 bucket.end());
    pending -= before - bucket.size();
    // no cell of the bucket can improve another one of it (a bucket spans the cheapest step), so
    // the costs do not depend on the order it is settled in; the targets do, where one of them
    // stops the search: only then is the bucket sorted, to settle cells in exact (cost, index)
    // order as a binary heap would
    bucket_targets.clear();
    if (need > 0)
      for (const auto& e : bucket)
        if (target[e.second] != 0) bucket_targets.push_back(e);
    const bool may_stop = need > 0 && settled_targets_.size() + bucket_targets.size() >= static_cast<std::size_t>(need);
    if (!may_stop && !sort_buckets_) {
      for (const auto& e : bucket) settle(e.first, e.second);
      std::sort(bucket_targets.begin(), bucket_targets.end());
      for (const auto& e : bucket_targets) settled_targets_.push_back(e.second);
      pending -= bucket.size();
      bucket.clear();
      continue;
    }
    std::sort(bucket.begin(), bucket.end());
    std::size_t i = 0;
    for (; i < bucket.size(); ++i) {
      const double d = bucket[i].first;
      const int c = bucket[i].second;
      if (need > 0 && target[c] != 0) {
        settled_targets_.push_back(c);
        if (static_cast<int>(settled_targets_.size()) >= need) {
          stopped = true;
          break;
        }
      }
      settle(d, c);
    }
    if (stopped) {
      // tentative costs of unsettled cells are not final: report them unreachable
      auto forget = [cost, parent](const std::pair<double, int>& e) {
        if (e.first == cost[e.second]) {
          cost[e.second] = kUnreachable;
          parent[e.second] = -1;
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
  refused_near_start_ = refused;
}

std::vector<int> CostMap::path_to(int goal) {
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

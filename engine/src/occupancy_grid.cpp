// Occupancy grid integration: integer Bresenham per beam, one update per cell per scan (a hit
// wins over a miss), log-odds or the original tool's counting model (reference 1.6).
#include "explora/occupancy_grid.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <atomic>
#include <cstdlib>

namespace explora {

namespace {

constexpr double kLutScale = 64.0;  // log-odds bins per unit
constexpr std::size_t kChangeLogLength = 256;  // modifications remembered (a step of 10 robots makes 10)

// one counter for every grid: a stamp names one state of one grid's contents
std::uint64_t next_stamp() {
  static std::atomic<std::uint64_t> counter{0};
  return ++counter;
}

// this scan's pending update of a cell (touched_ values); a hit outranks a miss
constexpr std::uint8_t kNone = 0;
constexpr std::uint8_t kMiss = 1;
constexpr std::uint8_t kHit = 2;

std::uint8_t exact_log_odds_percent(double l) {
  const double p = 1.0 - 1.0 / (1.0 + std::exp(l));
  return static_cast<std::uint8_t>(std::lround(100.0 * p));
}

}  // namespace

void GridConfig::validate(Validator& check) const {
  check.gt("resolution", resolution, 0.0);
  check.ge("margin", margin, 0.0);
  check.one_of("model", model, {"log-odds", "counting"});
  check.gt("log_odds_hit", log_odds_hit, 0.0);
  check.require(log_odds_miss < 0.0, "log_odds_miss", Validator::str(log_odds_miss), "must be < 0");
  check.require(log_odds_min < 0.0, "log_odds_min", Validator::str(log_odds_min), "must be < 0");
  check.gt("log_odds_max", log_odds_max, 0.0);
  check.in_range("counting_horizon", counting_horizon, 1, 255);
  check.one_of("anchoring", anchoring, {"none", "landmarks"});
  check.one_of("control_grid", control_grid, {"plain", "anchored"});
  check.gt("control_clamp", control_clamp, 0.0);
  check.one_of("control_obstacles", control_obstacles, {"kept", "recent", "none"});
  check.gt("control_obstacle_time", control_obstacle_time, 0.0);
  check.gt("submap_travel", submap_travel, 0.0);
  check.gt("submap_turn", submap_turn, 0.0);
  check.ge("release_min_share", release_min_share, 0.0);
}

GridConfig GridConfig::control_grid_config() const {
  GridConfig c = *this;
  c.log_odds_max = std::min(log_odds_max, control_clamp);
  c.log_odds_min = std::max(log_odds_min, -control_clamp);
  return c;
}

OccupancyGrid::OccupancyGrid(const GridGeometry& geometry, const GridConfig& config)
    : geometry_(geometry), config_(config) {
  const auto n = static_cast<std::size_t>(geometry_.size());
  if (config_.model == "counting") {
    occ_count_.assign(n, 0);
    total_count_.assign(n, 0);
  } else {
    log_odds_.assign(n, 0.0f);
    const int bins = std::max(1, static_cast<int>(std::ceil((config_.log_odds_max - config_.log_odds_min) * kLutScale)));
    percent_lut_lo_.resize(static_cast<std::size_t>(bins));
    percent_lut_hi_.resize(static_cast<std::size_t>(bins));
    for (int b = 0; b < bins; ++b) {
      percent_lut_lo_[static_cast<std::size_t>(b)] = exact_log_odds_percent(config_.log_odds_min + b / kLutScale);
      percent_lut_hi_[static_cast<std::size_t>(b)] = exact_log_odds_percent(config_.log_odds_min + (b + 1) / kLutScale);
    }
  }
  state_.assign(n, static_cast<std::uint8_t>(CellState::kUnknown));
  percent_.assign(n, 50);
  changed_mark_.assign(n, 0);
  changed_.reserve(1 << 14);
  stamp_ = log_base_ = next_stamp();
}

void OccupancyGrid::record_change(const CellRect& changed) {
  if (changed.empty()) return;
  if (log_.size() >= kChangeLogLength) {
    // forget the older half at once: the log is trimmed rarely, not at every change
    const std::size_t drop = log_.size() / 2;
    log_base_ = log_stamps_[drop - 1];
    log_.erase(log_.begin(), log_.begin() + static_cast<std::ptrdiff_t>(drop));
    log_stamps_.erase(log_stamps_.begin(), log_stamps_.begin() + static_cast<std::ptrdiff_t>(drop));
  }
  stamp_ = next_stamp();
  log_.push_back(changed);
  log_stamps_.push_back(stamp_);
}

bool OccupancyGrid::changes_since(std::uint64_t since, std::vector<CellRect>& out) const {
  if (since == stamp_) return true;
  std::size_t first;
  if (since == log_base_) {
    first = 0;
  } else {
    const auto it = std::find(log_stamps_.begin(), log_stamps_.end(), since);
    if (it == log_stamps_.end()) return false;
    first = static_cast<std::size_t>(it - log_stamps_.begin()) + 1;
  }
  out.insert(out.end(), log_.begin() + static_cast<std::ptrdiff_t>(first), log_.end());
  return true;
}

inline std::uint8_t OccupancyGrid::log_odds_percent(float l) const {
  // percent is monotone in l, so a bin whose two edges round alike holds one value
  const double x = (static_cast<double>(l) - config_.log_odds_min) * kLutScale;
  const int bins = static_cast<int>(percent_lut_lo_.size());
  const int b = std::clamp(static_cast<int>(std::floor(x)), 0, bins - 1);
  const std::uint8_t lo = percent_lut_lo_[static_cast<std::size_t>(b)];
  if (lo == percent_lut_hi_[static_cast<std::size_t>(b)]) return lo;
  return exact_log_odds_percent(l);
}

inline void OccupancyGrid::change_state(int index, CellState next) {
  const auto c = static_cast<std::size_t>(index);
  const auto prev = static_cast<CellState>(state_[c]);
  if (prev == next) return;
  if (prev == CellState::kUnknown) ++known_cells_;
  if (next == CellState::kUnknown) --known_cells_;
  state_[c] = static_cast<std::uint8_t>(next);
  if (!changed_mark_[c]) {
    changed_mark_[c] = 1;
    changed_.push_back(index);
  }
}

inline void OccupancyGrid::store_cell(int index, CellState next, std::uint8_t pct) {
  // a known cell never reads 50, and its percent agrees with its state
  if (next == CellState::kFree) pct = std::min<std::uint8_t>(pct, 49);
  else if (next == CellState::kOccupied) pct = std::max<std::uint8_t>(pct, 51);
  const auto c = static_cast<std::size_t>(index);
  if (pct != percent_[c] || static_cast<CellState>(state_[c]) != next)
    pending_.add(geometry_.cell_x(index), geometry_.cell_y(index));
  percent_[c] = pct;
  change_state(index, next);
}

inline void OccupancyGrid::store_evidence(int index) {
  const auto c = static_cast<std::size_t>(index);
  CellState next;
  std::uint8_t pct;
  if (!occ_count_.empty()) {
    const int occ = occ_count_[c], total = total_count_[c];
    if (total == 0) {
      next = CellState::kUnknown;
      pct = 50;
    } else {
      // value = 100 occ / total; exactly 50 counts as occupied (the original's value == 50 is unknown)
      next = 2 * occ < total ? CellState::kFree : CellState::kOccupied;
      pct = static_cast<std::uint8_t>((200 * occ + total) / (2 * total));
    }
  } else {
    next = log_odds_[c] > config_.occupied_threshold ? CellState::kOccupied : CellState::kFree;
    pct = log_odds_percent(log_odds_[c]);
  }
  store_cell(index, next, pct);
}

inline void OccupancyGrid::update_cell(int index, bool hit) {
  const auto c = static_cast<std::size_t>(index);
  if (!occ_count_.empty()) {
    const int horizon = config_.counting_horizon;
    int occ = occ_count_[c], total = total_count_[c];
    if (hit) {
      occ = std::min(occ + 1, horizon);
      total = std::min(total + 1, horizon);
    } else if (total < horizon) {
      ++total;
    } else if (occ > 0) {
      --occ;  // a saturated cell forgets old hits instead of counting more misses
    }
    occ_count_[c] = static_cast<std::uint8_t>(occ);
    total_count_[c] = static_cast<std::uint8_t>(total);
  } else {
    const double l = std::clamp(static_cast<double>(log_odds_[c]) + (hit ? config_.log_odds_hit : config_.log_odds_miss),
                                config_.log_odds_min, config_.log_odds_max);
    log_odds_[c] = static_cast<float>(l);
  }
  if (!contact_.empty() && (contact_[c] & kContactMarked)) return;  // touched: occupied while marked
  store_evidence(index);
}

void OccupancyGrid::set_log_odds(int index, float l, bool known) {
  const auto c = static_cast<std::size_t>(index);
  if (!contact_.empty() && (contact_[c] & kContactMarked)) return;  // touched: occupied while marked
  CellState next = CellState::kUnknown;
  std::uint8_t pct = 50;
  if (known) {
    log_odds_[c] = std::clamp(l, static_cast<float>(config_.log_odds_min), static_cast<float>(config_.log_odds_max));
    next = log_odds_[c] > config_.occupied_threshold ? CellState::kOccupied : CellState::kFree;
    pct = log_odds_percent(log_odds_[c]);
  } else {
    log_odds_[c] = 0.0f;
  }
  store_cell(index, next, pct);
}

void OccupancyGrid::assign(const std::vector<AssignedCell>& cells) {
  assert(occ_count_.empty() && "assign needs the log-odds model");
  pending_ = CellRect{};
  for (const AssignedCell& c : cells) set_log_odds(c.index, c.log_odds, c.known);
  record_change(pending_);
}

void OccupancyGrid::copy_cells(const OccupancyGrid& source, const std::vector<CellRect>& rects,
                               const std::vector<std::uint8_t>& skip) {
  assert(source.geometry_ == geometry_ && source.occ_count_.empty() == occ_count_.empty() && "copy_cells from another kind of grid");
  if (!source.contact_.empty() && contact_.empty()) contact_.assign(static_cast<std::size_t>(geometry_.size()), 0);
  CellRect changed;
  for (const CellRect& r : rects)
    for (int y = std::max(0, r.y0); y <= std::min(geometry_.height - 1, r.y1); ++y)
      for (int x = std::max(0, r.x0); x <= std::min(geometry_.width - 1, r.x1); ++x) {
        const int i = geometry_.index(x, y);
        const auto c = static_cast<std::size_t>(i);
        if (skip[c] != 0) continue;
        if (occ_count_.empty()) {
          log_odds_[c] = source.log_odds_[c];
        } else {
          occ_count_[c] = source.occ_count_[c];
          total_count_[c] = source.total_count_[c];
        }
        if (!contact_.empty()) contact_[c] = source.contact_.empty() ? 0 : source.contact_[c];
        percent_[c] = source.percent_[c];
        change_state(i, source.state(i));
        changed.add(x, y);
      }
  record_change(changed);
}

void ScanTracer::trace(const OccupancyGrid& grid, const LaserScan& scan, const LaserConfig& laser,
                       std::vector<ScanCell>& out) {
  out.clear();
  const bool counting = !grid.occ_count_.empty();
  const GridGeometry& g = grid.geometry();
  if (touched_.size() != static_cast<std::size_t>(g.size())) touched_.assign(static_cast<std::size_t>(g.size()), kNone);
  const double sx = scan.sensor_pose.x, sy = scan.sensor_pose.y;
  // a diverged estimate must not turn into wild cell coordinates
  if (!std::isfinite(sx) || !std::isfinite(sy) || !std::isfinite(scan.sensor_pose.theta)) return;
  const int x0 = g.world_to_cell_x(sx), y0 = g.world_to_cell_y(sy);
  const bool start_inside = g.in_bounds(x0, y0);
  const int beams = std::min(static_cast<int>(scan.ranges.size()), laser.beams);
  const double hit_range_limit = laser.range_max * (1.0 - laser.sigma);
  std::uint8_t* touched = touched_.data();
  // the beams' directions as the simulated scan computed them, where it was taken at this heading
  const Eigen::Vector2d* directions =
      scan.has_directions(laser, scan.sensor_pose.theta) ? scan.directions.data() : nullptr;

  for (int i = 0; i < beams; ++i) {
    const double range = std::min(static_cast<double>(scan.ranges[static_cast<std::size_t>(i)]), laser.range_max);
    if (!(range >= laser.range_min)) continue;  // also drops NaN
    const bool echo = static_cast<std::size_t>(i) < scan.hit.size() && scan.hit[static_cast<std::size_t>(i)];
    const Eigen::Vector2d dir = directions != nullptr ? directions[i] : laser.direction(i, scan.sensor_pose.theta);
    const int x1 = g.world_to_cell_x(sx + range * dir.x());
    const int y1 = g.world_to_cell_y(sy + range * dir.y());

    // integer Bresenham over n cells from (x0, y0) to (x1, y1) inclusive
    const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
    const int step_x = x0 < x1 ? 1 : -1, step_y = y0 < y1 ? 1 : -1;
    const int n = std::max(dx, -dy) + 1;
    // cells [0, misses) were crossed; the end cell (n - 1) may be a hit
    int misses;
    bool end_hit;
    if (counting) {
      const int mark_cells = static_cast<int>(std::floor(laser.sigma * range / g.resolution)) + 1;
      misses = std::max(0, n - mark_cells);
      end_hit = echo && range < hit_range_limit;
    } else {
      end_hit = echo;
      misses = end_hit ? n - 1 : n;  // a beam without echo clears its end cell too
    }
    const bool end_inside = g.in_bounds(x1, y1);
    int err = dx + dy;
    if (start_inside && end_inside) {
      // the grid is convex: the whole beam is inside, step the index directly
      int c = g.index(x0, y0);
      const int cx = step_x, cy = step_y * g.width;
      for (int k = 0; k < misses; ++k) {
        if (touched[c] == kNone) {
          touched[c] = kMiss;
          touched_list_.push_back(c);
        }
        // branch-free step: the minor-axis step is data dependent and mispredicts
        const int e2 = 2 * err;
        const int mx = -static_cast<int>(e2 >= dy), my = -static_cast<int>(e2 <= dx);
        err += (dy & mx) + (dx & my);
        c += (cx & mx) + (cy & my);
      }
    } else {
      int x = x0, y = y0;
      for (int k = 0; k < misses; ++k) {
        if (g.in_bounds(x, y) && touched[g.index(x, y)] == kNone) {
          touched[g.index(x, y)] = kMiss;
          touched_list_.push_back(g.index(x, y));
        }
        const int e2 = 2 * err;
        if (e2 >= dy) { err += dy; x += step_x; }
        if (e2 <= dx) { err += dx; y += step_y; }
      }
    }
    if (end_hit && end_inside) {
      const int c = g.index(x1, y1);
      if (touched[c] == kNone) touched_list_.push_back(c);
      touched[c] = kHit;  // a hit wins over a miss of the same scan
    }
  }

  out.reserve(touched_list_.size());
  for (const int c : touched_list_) {
    out.push_back({c, touched[c] == kHit});
    touched[c] = kNone;
  }
  touched_list_.clear();
}

void OccupancyGrid::integrate(const LaserScan& scan, const LaserConfig& laser) {
  tracer_.trace(*this, scan, laser, scan_cells_);
  apply(scan_cells_);
}

void OccupancyGrid::apply(const std::vector<ScanCell>& cells) {
  pending_ = CellRect{};
  for (const ScanCell& c : cells) update_cell(c.index, c.hit);
  record_change(pending_);
}

void OccupancyGrid::set_state(int index, CellState state) {
  assert(index >= 0 && index < geometry_.size() && "set_state outside the grid");
  const auto c = static_cast<std::size_t>(index);
  const bool occupied = state == CellState::kOccupied;
  if (!occ_count_.empty()) {
    const auto h = static_cast<std::uint8_t>(config_.counting_horizon);
    total_count_[c] = state == CellState::kUnknown ? 0 : h;
    occ_count_[c] = occupied ? h : 0;
  } else {
    log_odds_[c] = state == CellState::kUnknown ? 0.0f
                   : static_cast<float>(occupied ? config_.log_odds_max : config_.log_odds_min);
  }
  if (state == CellState::kUnknown) percent_[c] = 50;
  else if (!occ_count_.empty()) percent_[c] = occupied ? 100 : 0;
  else percent_[c] = std::clamp<std::uint8_t>(log_odds_percent(log_odds_[c]), occupied ? 51 : 0, occupied ? 100 : 49);
  // one cell: stamped as changed whatever it held, which is cheap and never wrong
  record_change(CellRect{geometry_.cell_x(index), geometry_.cell_y(index), geometry_.cell_x(index), geometry_.cell_y(index)});
  change_state(index, state);
}

bool OccupancyGrid::mark_contact(int index) {
  assert(index >= 0 && index < geometry_.size() && "mark_contact outside the grid");
  if (contact_.empty()) contact_.assign(static_cast<std::size_t>(geometry_.size()), 0);
  const auto c = static_cast<std::size_t>(index);
  if (contact_[c] & kContactMarked) return false;
  set_state(index, CellState::kOccupied);
  contact_[c] |= kContactMarked;
  return true;
}

std::vector<int> OccupancyGrid::contacts_read_free() const {
  std::vector<int> cells;
  if (contact_.empty()) return cells;
  const bool counting = !occ_count_.empty();
  for (std::size_t c = 0; c < contact_.size(); ++c) {
    if (contact_[c] != kContactMarked) continue;  // not marked, or released once already
    const bool free = counting ? total_count_[c] > 0 && 2 * occ_count_[c] < total_count_[c]
                               : log_odds_[c] <= config_.occupied_threshold;
    if (free) cells.push_back(static_cast<int>(c));
  }
  return cells;
}

void OccupancyGrid::release_contacts(const std::vector<int>& cells) {
  pending_ = CellRect{};
  for (const int index : cells) {
    assert(is_contact(index) && "release_contacts of a cell not marked");
    contact_[static_cast<std::size_t>(index)] = kContactReleased;
    store_evidence(index);
  }
  record_change(pending_);
}

void OccupancyGrid::restore_contacts(const std::vector<int>& cells) {
  for (const int index : cells) {
    contact_[static_cast<std::size_t>(index)] = 0;
    mark_contact(index);
  }
}

std::vector<int> OccupancyGrid::take_changed() {
  for (const int c : changed_) changed_mark_[static_cast<std::size_t>(c)] = 0;
  std::vector<int> out;
  out.swap(changed_);
  changed_.reserve(out.capacity());
  return out;
}

}  // namespace explora

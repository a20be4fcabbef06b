#include "explora/stalled_passages.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

namespace explora {

StalledPassages::StalledPassages(double passage_radius, double backoff, int tries)
    : radius_(passage_radius), backoff_(backoff), tries_(tries) {}

void StalledPassages::record(const GridGeometry& geo, const std::vector<int>& path, const Eigen::Vector2d& position,
                             double time, nlohmann::json& data) {
  if (path.empty()) return;
  // from the path cell nearest the robot, on to the first one a passage radius and a cell away
  std::size_t i = nearest_path_cell(geo, path, position);
  while (i + 1 < path.size() && (geo.cell_center(path[i]) - position).norm() < radius_ + geo.resolution - 1e-9) ++i;
  record_at(geo, path[i], time, data);
}

bool StalledPassages::record_at(const GridGeometry& geo, int cell, double time, nlohmann::json& data) {
  const double same_place = radius_ / geo.resolution;  // cells
  auto same = std::find_if(stalls_.begin(), stalls_.end(), [&](const Stall& q) {
    return std::hypot(geo.cell_x(q.cell) - geo.cell_x(cell), geo.cell_y(q.cell) - geo.cell_y(cell)) <= same_place;
  });
  if (same == stalls_.end()) same = stalls_.insert(stalls_.end(), Stall{cell, 0, 0.0});
  if (std::isinf(same->until)) return false;  // closed for good already
  same->cell = cell;
  ++same->tries;
  const bool for_good = same->tries >= (same->reopened ? 2 * tries_ : tries_);
  // a reopened place's second round waits no longer than the first round's last try did: a team
  // whose robots all wait longer than simulation.stuck_time (300 s) would be ended `stuck`
  const int doublings = std::min(same->tries, tries_) - 1;
  same->until = for_good ? std::numeric_limits<double>::infinity() : time + backoff_ * std::pow(2.0, doublings);
  generation_ += for_good;
  const Eigen::Vector2d c = geo.cell_center(cell);
  data["stall"] = {c.x(), c.y()};
  data["stall_tries"] = same->tries;
  if (std::isinf(same->until)) data["passage_closed"] = true;
  else data["passage_closed_until_s"] = same->until;
  if (same->reopened) data["reopened_before"] = true;
  return true;
}

int StalledPassages::reopen_cutting_off(const GridGeometry& geo, double time, const CutsOff& cuts_off,
                                        nlohmann::json& reopened) {
  std::vector<Stall*> eligible;
  std::vector<const Stall*> reopened_before;
  for (Stall& q : stalls_) {
    if (!std::isinf(q.until)) continue;
    if (q.reopened) reopened_before.push_back(&q);
    else eligible.push_back(&q);
  }
  if (eligible.empty()) return 0;
  std::vector<std::uint8_t> mask = closed_for_good_cells(geo);
  if (!cuts_off(mask)) return 0;
  std::vector<int> set;
  const auto only = [&](const auto& places) {
    std::fill(mask.begin(), mask.end(), 0);
    for (const auto* q : places) close_disc(geo, q->cell, mask, set);
    return cuts_off(mask);
  };
  if (!reopened_before.empty() && only(reopened_before)) return 0;  // reopening the others would not help
  std::vector<Stall*> culprits;
  if (eligible.size() + reopened_before.size() > 1)
    for (Stall* q : eligible)
      if (only(std::vector<const Stall*>{q})) culprits.push_back(q);
  if (culprits.empty()) culprits = eligible;  // only together do they cut it off
  for (Stall* q : culprits) {
    q->until = time + backoff_ * std::pow(2.0, q->tries - 1);
    q->reopened = true;
    ++reopened_;
    const Eigen::Vector2d c = geo.cell_center(q->cell);
    reopened.push_back({{"at", {c.x(), c.y()}}, {"until_s", q->until}});
  }
  ++generation_;
  return static_cast<int>(culprits.size());
}

std::vector<std::uint8_t> StalledPassages::closed_for_good_cells(const GridGeometry& geo) const {
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(geo.size()), 0);
  std::vector<int> set;
  for (const Stall& q : stalls_)
    if (std::isinf(q.until)) close_disc(geo, q.cell, mask, set);
  return mask;
}

void StalledPassages::close_disc(const GridGeometry& geo, int cell, std::vector<std::uint8_t>& mask,
                                 std::vector<int>& set) const {
  const int r = static_cast<int>(std::floor(radius_ / geo.resolution + 1e-9));
  const int cx = geo.cell_x(cell), cy = geo.cell_y(cell);
  for (int y = std::max(0, cy - r); y <= std::min(geo.height - 1, cy + r); ++y)
    for (int x = std::max(0, cx - r); x <= std::min(geo.width - 1, cx + r); ++x) {
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > r * r) continue;
      auto& m = mask[static_cast<std::size_t>(geo.index(x, y))];
      if (m == 0) set.push_back(geo.index(x, y));
      m = 1;
    }
}

const std::vector<std::uint8_t>* StalledPassages::closed(const GridGeometry& geo, double time) {
  for (const int c : closed_list_) closed_[static_cast<std::size_t>(c)] = 0;
  closed_list_.clear();
  if (stalls_.empty()) return nullptr;
  if (closed_.size() != static_cast<std::size_t>(geo.size())) closed_.assign(static_cast<std::size_t>(geo.size()), 0);
  for (const Stall& q : stalls_)
    if (q.until > time) close_disc(geo, q.cell, closed_, closed_list_);
  return closed_list_.empty() ? nullptr : &closed_;
}

double StalledPassages::next_reopening(double time) const {
  double next = -1.0;
  for (const Stall& q : stalls_)
    if (q.until > time && !std::isinf(q.until) && (next < 0.0 || q.until < next)) next = q.until;
  return next;
}

int StalledPassages::closed_for_good() const {
  return static_cast<int>(std::count_if(stalls_.begin(), stalls_.end(), [](const Stall& q) { return std::isinf(q.until); }));
}

}  // namespace explora

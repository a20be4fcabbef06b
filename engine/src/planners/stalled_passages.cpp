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
  std::size_t i = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < path.size(); ++k) {
    const double d = (geo.cell_center(path[k]) - position).squaredNorm();
    if (d < best) {
      best = d;
      i = k;
    }
  }
  while (i + 1 < path.size() && (geo.cell_center(path[i]) - position).norm() < radius_ + geo.resolution - 1e-9) ++i;
  const int cell = path[i];
  const double same_place = radius_ / geo.resolution;  // cells
  auto same = std::find_if(stalls_.begin(), stalls_.end(), [&](const Stall& q) {
    return std::hypot(geo.cell_x(q.cell) - geo.cell_x(cell), geo.cell_y(q.cell) - geo.cell_y(cell)) <= same_place;
  });
  if (same == stalls_.end()) same = stalls_.insert(stalls_.end(), Stall{cell, 0, 0.0});
  if (std::isinf(same->until)) return;  // closed for good already
  same->cell = cell;
  ++same->tries;
  same->until = same->tries >= tries_ ? std::numeric_limits<double>::infinity()
                                      : time + backoff_ * std::pow(2.0, same->tries - 1);
  const Eigen::Vector2d c = geo.cell_center(cell);
  data["stall"] = {c.x(), c.y()};
  data["stall_tries"] = same->tries;
  if (std::isinf(same->until)) data["passage_closed"] = true;
  else data["passage_closed_until_s"] = same->until;
}

const std::vector<std::uint8_t>* StalledPassages::closed(const GridGeometry& geo, double time) {
  for (const int c : closed_list_) closed_[static_cast<std::size_t>(c)] = 0;
  closed_list_.clear();
  if (stalls_.empty()) return nullptr;
  if (closed_.size() != static_cast<std::size_t>(geo.size())) closed_.assign(static_cast<std::size_t>(geo.size()), 0);
  const int r = static_cast<int>(std::floor(radius_ / geo.resolution + 1e-9));
  for (const Stall& q : stalls_) {
    if (q.until <= time) continue;
    const int cx = geo.cell_x(q.cell), cy = geo.cell_y(q.cell);
    for (int y = std::max(0, cy - r); y <= std::min(geo.height - 1, cy + r); ++y)
      for (int x = std::max(0, cx - r); x <= std::min(geo.width - 1, cx + r); ++x) {
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > r * r) continue;
        auto& m = closed_[static_cast<std::size_t>(geo.index(x, y))];
        if (m == 0) closed_list_.push_back(geo.index(x, y));
        m = 1;
      }
  }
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

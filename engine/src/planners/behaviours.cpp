#include "planners/behaviours.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "explora/planners/reactive.h"
#include "unit_range.h"

namespace explora {

void BehaviourField::reset(const GridGeometry& geometry, const Pose2& pose, int window_cells) {
  geometry_ = geometry;
  side_ = window_cells;
  half_ = window_cells / 2;
  rx_ = geometry.world_to_cell_x(pose.x);
  ry_ = geometry.world_to_cell_y(pose.y);
  total_.assign(static_cast<std::size_t>(side_ * side_), 0.0);
  field_.resize(total_.size());
}

void BehaviourField::accumulate(double weight) {
  normalise_to_unit_range(field_);
  for (std::size_t k = 0; k < total_.size(); ++k) total_[k] += weight * field_[k];
}

void BehaviourField::add_cells(const std::vector<int>& cells, double weight, double sigma_m, bool attractive) {
  if (weight == 0.0 || cells.empty()) return;
  const double sigma = sigma_m / geometry_.resolution;
  int bx0 = std::numeric_limits<int>::max(), bx1 = std::numeric_limits<int>::min();
  int by0 = bx0, by1 = bx1;
  for (int c : cells) {
    const int x = geometry_.cell_x(c), y = geometry_.cell_y(c);
    bx0 = std::min(bx0, x), bx1 = std::max(bx1, x);
    by0 = std::min(by0, y), by1 = std::max(by1, y);
  }
  const int wx0 = rx_ - half_, wy0 = ry_ - half_, wx1 = wx0 + side_ - 1, wy1 = wy0 + side_ - 1;
  // the largest |window - source| offset along either axis
  const int reach = std::max({std::abs(bx1 - wx0), std::abs(wx1 - bx0), std::abs(by1 - wy0), std::abs(wy1 - by0)});
  table_.resize(static_cast<std::size_t>(reach) + 1);
  for (int d = 0; d <= reach; ++d) table_[static_cast<std::size_t>(d)] = std::exp(-d * d / (2.0 * sigma * sigma));
  auto g = [&](int d) { return table_[static_cast<std::size_t>(d < 0 ? -d : d)]; };

  // exp(-(dx^2 + dy^2)/2s^2) = g(dx) g(dy): per window row j the column sums over sources, then
  // one pass over the columns for each window cell
  const int columns = bx1 - bx0 + 1;
  rows_.assign(static_cast<std::size_t>(side_) * static_cast<std::size_t>(columns), 0.0);
  for (int c : cells) {
    const int x = geometry_.cell_x(c) - bx0, y = geometry_.cell_y(c);
    for (int j = 0; j < side_; ++j) rows_[static_cast<std::size_t>(j * columns + x)] += g(wy0 + j - y);
  }
  const double sign = attractive ? -1.0 : 1.0;
  for (int j = 0; j < side_; ++j) {
    const double* row = rows_.data() + static_cast<std::ptrdiff_t>(j) * columns;
    for (int i = 0; i < side_; ++i) {
      double s = 0.0;
      for (int x = 0; x < columns; ++x)
        if (row[x] != 0.0) s += g(wx0 + i - (bx0 + x)) * row[x];
      field_[static_cast<std::size_t>(j * side_ + i)] = sign * s;
    }
  }
  accumulate(weight);
}

void BehaviourField::add_points(const std::vector<Eigen::Vector2d>& points, double weight, double sigma_m,
                                bool attractive) {
  if (weight == 0.0 || points.empty()) return;
  const double sigma = sigma_m / geometry_.resolution, s2 = 2.0 * sigma * sigma;
  // points in cell coordinates, where cell ix has its centre at ix
  std::vector<Eigen::Vector2d> q;
  q.reserve(points.size());
  for (const auto& p : points)
    q.emplace_back((p.x() - geometry_.origin_x) / geometry_.resolution - 0.5,
                   (p.y() - geometry_.origin_y) / geometry_.resolution - 0.5);
  double d2_min = std::numeric_limits<double>::infinity();
  for (const auto& p : q)
    for (int j = 0; j < side_; ++j)
      for (int i = 0; i < side_; ++i) {
        const double ex = rx_ - half_ + i - p.x(), ey = ry_ - half_ + j - p.y();
        d2_min = std::min(d2_min, ex * ex + ey * ey);
      }
  const double sign = attractive ? -1.0 : 1.0;
  for (int j = 0; j < side_; ++j)
    for (int i = 0; i < side_; ++i) {
      double s = 0.0;
      for (const auto& p : q) {
        const double ex = rx_ - half_ + i - p.x(), ey = ry_ - half_ + j - p.y();
        s += std::exp(-(ex * ex + ey * ey - d2_min) / s2);
      }
      field_[static_cast<std::size_t>(j * side_ + i)] = sign * s;
    }
  accumulate(weight);
}

void BehaviourField::add(const std::vector<int>& cells, const BehaviourGain& gain, bool attractive) {
  add_cells(cells, gain.weight, gain.sigma, attractive);
}

void BehaviourField::add(const std::vector<Eigen::Vector2d>& points, const BehaviourGain& gain, bool attractive) {
  add_points(points, gain.weight, gain.sigma, attractive);
}

Steering BehaviourField::steer(double local_minimum_cells2) const {
  std::size_t arg_min = 0;
  for (std::size_t k = 1; k < total_.size(); ++k)
    if (total_[k] < total_[arg_min]) arg_min = k;
  const double p_max = *std::max_element(total_.begin(), total_.end());
  const int mi = static_cast<int>(arg_min) % side_, mj = static_cast<int>(arg_min) / side_;
  double wsum = 0.0, cx = 0.0, cy = 0.0;
  for (int j = std::max(0, mj - 1); j <= std::min(side_ - 1, mj + 1); ++j)
    for (int i = std::max(0, mi - 1); i <= std::min(side_ - 1, mi + 1); ++i) {
      const double w = p_max - total_[static_cast<std::size_t>(j * side_ + i)];
      wsum += w;
      cx += w * (i - half_);
      cy += w * (j - half_);
    }
  Steering out;
  if (wsum > 0.0) out.direction = {cx / wsum, cy / wsum};
  out.local_minimum = out.direction.squaredNorm() < local_minimum_cells2;
  return out;
}

void occupied_near_window(const OccupancyGrid& grid, int cx, int cy, int half, double sigma_m, std::vector<int>& out) {
  const GridGeometry& g = grid.geometry();
  const std::uint8_t* st = grid.states().data();
  const int reach = half + static_cast<int>(std::ceil(3.0 * sigma_m / g.resolution));
  const int x0 = std::max(0, cx - reach), x1 = std::min(g.width - 1, cx + reach);
  const int y0 = std::max(0, cy - reach), y1 = std::min(g.height - 1, cy + reach);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (st[g.index(x, y)] == static_cast<std::uint8_t>(CellState::kOccupied)) out.push_back(g.index(x, y));
}

VelocityCommand command_for(const Steering& steering, const Pose2& pose, const Eigen::Vector2d& fallback,
                            const ControllerConfig& config, double v_max, double w_max) {
  if (!steering.local_minimum) return unicycle_law(pose, steering.direction, config, v_max, w_max);
  VelocityCommand cmd;
  cmd.w = unicycle_law(pose, fallback, config, v_max, w_max).w;
  return cmd;
}

bool StallWatch::stalled(const Pose2& pose, double t, double window) {
  constexpr double kPlaceRadius = 0.5;  // m: a loop this wide is no way out of a spot
  constexpr double kPlaceWindows = 10.0;
  bool circling = false;
  if (!place_armed_ || std::hypot(pose.x - place_.x, pose.y - place_.y) > kPlaceRadius) {
    place_armed_ = true;
    place_ = pose;
    place_time_ = t;
  } else if (window > 0.0 && t - place_time_ >= kPlaceWindows * window) {
    circling = true;
    place_time_ = t;
  }
  if (!armed_ || std::hypot(pose.x - anchor_.x, pose.y - anchor_.y) > 0.1 ||
      std::abs(wrap_angle(pose.theta - anchor_.theta)) > 0.2) {
    armed_ = true;
    anchor_ = pose;
    anchor_time_ = t;
    return circling;
  }
  if (window <= 0.0 || t - anchor_time_ < window) return circling;
  anchor_time_ = t;
  place_time_ = t;  // one stall, not two
  return true;
}

}  // namespace explora

#include "track_retreat.h"

#include <algorithm>
#include <cmath>

#include "explora/robot.h"

namespace explora {

namespace {

// the forward arc (v, w) that unicycle_step takes from b to a in dt; lateral: how far a lies off
// that arc (0 for a step of the simulated motion, more where an estimate was corrected)
VelocityCommand arc_between(const Pose2& b, const Pose2& a, double dt, double& lateral) {
  const double w = wrap_angle(a.theta - b.theta) / dt;
  const double mid = b.theta + 0.5 * w * dt;
  const double dx = a.x - b.x, dy = a.y - b.y;
  lateral = std::abs(-dx * std::sin(mid) + dy * std::cos(mid));
  return {(dx * std::cos(mid) + dy * std::sin(mid)) / dt, w};
}

// whether every occupied cell's centre lies farther than `limit` from p
bool room_to_turn(const OccupancyGrid& grid, const Eigen::Vector2d& p, double limit) {
  const GridGeometry& g = grid.geometry();
  const std::uint8_t* st = grid.states().data();
  const int x0 = std::max(0, g.world_to_cell_x(p.x() - limit)), x1 = std::min(g.width - 1, g.world_to_cell_x(p.x() + limit));
  const int y0 = std::max(0, g.world_to_cell_y(p.y() - limit)), y1 = std::min(g.height - 1, g.world_to_cell_y(p.y() + limit));
  const double limit2 = limit * limit;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (st[g.index(x, y)] == kOccupiedCell && (g.cell_center(x, y) - p).squaredNorm() <= limit2) return false;
  return true;
}

}  // namespace

TrackRetreat::TrackRetreat(const ControllerConfig& config, double dt, double v_max, double w_max)
    : dt_(dt),
      v_max_(v_max),
      w_max_(w_max),
      window_steps_(config.wedge_window > 0.0 ? std::max(2, static_cast<int>(std::ceil(config.wedge_window / dt))) : 0),
      blocked_needed_(std::max(1, static_cast<int>(std::ceil(config.wedge_blocked_share * window_steps_)))),
      wedge_radius_(config.wedge_radius),
      retreat_distance_(config.retreat_distance),
      guard_margin_(config.guard_margin),
      history_steps_(static_cast<std::size_t>(std::ceil(config.retreat_history / dt)) + 1) {}

void TrackRetreat::observe(const Pose2& pose, bool blocked) {
  if (window_steps_ == 0) return;
  if (commanded_) {
    commanded_ = false;
    if (!blocked) {
      if (arcs_.empty()) track_.resize(resume_size_);  // back at the track's pose resume_size_ - 1
      return;
    }
    // the arc did not go through: what is left of the track no longer joins this pose
    arcs_.clear();
    track_.clear();
  }
  track_.push_back(pose);
  if (track_.size() > history_steps_) track_.pop_front();
  blocked_.push_back(blocked);
  blocked_in_window_ += blocked;
  if (static_cast<int>(blocked_.size()) > window_steps_) {
    blocked_in_window_ -= blocked_.front();
    blocked_.pop_front();
  }
}

bool TrackRetreat::wedged() const {
  if (window_steps_ == 0 || active() || static_cast<int>(blocked_.size()) < window_steps_ ||
      blocked_in_window_ < blocked_needed_ || track_.size() <= static_cast<std::size_t>(window_steps_))
    return false;
  const Eigen::Vector2d began = track_[track_.size() - 1 - static_cast<std::size_t>(window_steps_)].position();
  for (std::size_t k = track_.size() - static_cast<std::size_t>(window_steps_); k < track_.size(); ++k)
    if ((track_[k].position() - began).norm() > wedge_radius_) return false;
  return true;
}

double TrackRetreat::start(const OccupancyGrid& grid, const std::vector<Eigen::Vector2d>& footprint) {
  arcs_.clear();
  if (track_.size() < 2) return 0.0;
  double reach = 0.0;
  for (const Eigen::Vector2d& v : footprint) reach = std::max(reach, v.norm());
  const double room = reach + guard_margin_ + 0.5 * grid.geometry().resolution;
  const Eigen::Vector2d wedge = track_.back().position();
  double distance = 0.0;
  std::size_t end = track_.size() - 1;  // the pose the retreat ends at
  for (std::size_t k = track_.size() - 1; k > 0; --k) {
    double lateral = 0.0;
    const VelocityCommand forward = arc_between(track_[k - 1], track_[k], dt_, lateral);
    // no arc of the robot's drives this step: an estimate corrected, or a pose from before a gap
    if (std::abs(forward.v) > 1.05 * v_max_ || std::abs(forward.w) > 1.05 * w_max_ || lateral > 0.01) break;
    end = k - 1;
    if (std::abs(forward.v) * dt_ > 1e-9 || std::abs(forward.w) * dt_ > 1e-9) arcs_.push_back({-forward.v, -forward.w});
    distance += std::abs(forward.v) * dt_;
    const Eigen::Vector2d at = track_[end].position();
    if (distance >= retreat_distance_) break;
    if ((at - wedge).norm() > wedge_radius_ && room_to_turn(grid, at, room)) break;
  }
  if (arcs_.empty()) return 0.0;
  std::reverse(arcs_.begin(), arcs_.end());  // the next arc last
  resume_size_ = end + 1;
  blocked_.clear();
  blocked_in_window_ = 0;
  return distance;
}

VelocityCommand TrackRetreat::command() {
  const VelocityCommand c = arcs_.back();
  arcs_.pop_back();
  commanded_ = true;
  return c;
}

}  // namespace explora

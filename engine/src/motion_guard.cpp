#include "explora/motion_guard.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "explora/robot.h"

namespace explora {

double signed_distance_to_polygon(const Eigen::Vector2d& point, const std::vector<Eigen::Vector2d>& polygon) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++)
    d = std::min(d, point_segment_distance(point, Segment{polygon[j], polygon[i]}));
  return point_in_polygon(point, polygon) ? -d : d;
}

namespace {

// the occupied cells' centres within radius of p, gathered once for every candidate motion
void occupied_near(const OccupancyGrid& grid, const Eigen::Vector2d& p, double radius, std::vector<Eigen::Vector2d>& out) {
  out.clear();
  const GridGeometry& g = grid.geometry();
  const std::uint8_t* st = grid.states().data();
  const int x0 = std::max(0, g.world_to_cell_x(p.x() - radius)), x1 = std::min(g.width - 1, g.world_to_cell_x(p.x() + radius));
  const int y0 = std::max(0, g.world_to_cell_y(p.y() - radius)), y1 = std::min(g.height - 1, g.world_to_cell_y(p.y() + radius));
  const double r2 = radius * radius;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      if (st[g.index(x, y)] != kOccupiedCell) continue;
      const Eigen::Vector2d c = g.cell_center(x, y);
      if ((c - p).squaredNorm() <= r2) out.push_back(c);
    }
}

double clearance_at(const std::vector<Eigen::Vector2d>& cells, const Pose2& pose, const std::vector<Eigen::Vector2d>& footprint,
                    double none) {
  double d = none;
  for (const Eigen::Vector2d& c : cells) d = std::min(d, signed_distance_to_polygon(pose.inverse_transform(c), footprint));
  return d;
}

double footprint_reach(const std::vector<Eigen::Vector2d>& footprint) {
  double r = 0.0;
  for (const Eigen::Vector2d& v : footprint) r = std::max(r, v.norm());
  return r;
}

}  // namespace

double footprint_clearance(const OccupancyGrid& grid, const Pose2& pose, const std::vector<Eigen::Vector2d>& footprint,
                           double search_radius) {
  thread_local std::vector<Eigen::Vector2d> cells;
  occupied_near(grid, pose.position(), search_radius, cells);
  return clearance_at(cells, pose, footprint, search_radius);
}

GuardedCommand guard_command(const OccupancyGrid& grid, const Pose2& pose, const std::vector<Eigen::Vector2d>& footprint,
                             const VelocityCommand& command, const Eigen::Vector2d* target,
                             const ControllerConfig& config, double v_max, double w_max, double dt) {
  GuardedCommand out{command, GuardAction::kPassed};
  if (!config.footprint_guard || footprint.size() < 3) return out;
  // every cell that any candidate's footprint can come within the margin of
  const double margin = config.guard_margin;
  const double radius = footprint_reach(footprint) + margin + std::max(std::abs(command.v), v_max) * dt +
                        grid.geometry().resolution;
  thread_local std::vector<Eigen::Vector2d> cells;
  occupied_near(grid, pose.position(), radius, cells);
  if (cells.empty()) return out;
  const double floor = std::min(margin, clearance_at(cells, pose, footprint, radius)) - 1e-9;
  const auto passes = [&](const VelocityCommand& c) {
    for (const double f : {0.5, 1.0})
      if (clearance_at(cells, unicycle_step(pose, c.v, c.w, f * dt), footprint, radius) < floor) return false;
    return true;
  };
  if (passes(command)) return out;
  double alpha = 0.0;
  if (target && (*target - pose.position()).squaredNorm() > 0.0) {
    const Eigen::Vector2d direction = *target - pose.position();
    alpha = wrap_angle(std::atan2(direction.y(), direction.x()) - pose.theta);
    // toward the target, at full speed, then slower: a gap the grid shows just wide enough is
    // crept through instead of being refused for the length of a full step
    const VelocityCommand pursue = unicycle_law(pose, direction, config, v_max, w_max);
    for (const double scale : {1.0, 0.5, 0.25}) {
      const VelocityCommand c{scale * pursue.v, pursue.w};
      if (passes(c)) return {c, GuardAction::kToTarget};
    }
    // a turn of no more than a few degrees would leave the robot where it is for ever
    if (std::abs(alpha) > 0.05) {
      const VelocityCommand turn{0.0, std::clamp(config.k_turn * alpha, -w_max, w_max)};
      if (passes(turn)) return {turn, GuardAction::kTurnInPlace};
    }
  }
  // where the body cannot turn toward a target behind it (a square in a corridor not much wider
  // than itself), straight back the way it came; with the target ahead, backing off would only
  // shuttle the robot before the same gap
  const bool behind = !target || std::abs(alpha) > 0.5 * kPi;
  if (behind) {
    const VelocityCommand back{-config.bump_backoff_speed, 0.0};
    if (passes(back)) return {back, GuardAction::kReverse};
  }
  out.action = GuardAction::kNoSafeMotion;
  return out;
}

}  // namespace explora

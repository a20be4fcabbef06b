// Path following (reference 2.0): carrot in line of sight, Gaussian potentials on a small window
// around the robot, unicycle law.
#include "explora/controller.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "grid_line_of_sight.h"
#include "unit_range.h"

namespace explora {

namespace {

// exp(-d2 / (2 sigma^2)) by integer squared distance, rebuilt only when the parameters change
const std::vector<double>& gaussian_table(double sigma_cells, int max_d2) {
  thread_local std::vector<double> table;
  thread_local double table_sigma = -1.0;
  if (table_sigma != sigma_cells || static_cast<int>(table.size()) != max_d2 + 1) {
    table.resize(static_cast<std::size_t>(max_d2) + 1);
    for (int d2 = 0; d2 <= max_d2; ++d2)
      table[static_cast<std::size_t>(d2)] = std::exp(-d2 / (2.0 * sigma_cells * sigma_cells));
    table_sigma = sigma_cells;
  }
  return table;
}

// True when the straight line from p to q comes no nearer to any occupied cell's centre than
// `clearance`, or than p itself is to its nearest one when that is less (a robot already close to
// a wall may drive along it or away, not closer).
bool line_keeps_clear(const OccupancyGrid& grid, const Eigen::Vector2d& p, const Eigen::Vector2d& q, double clearance) {
  const GridGeometry& g = grid.geometry();
  const std::uint8_t* st = grid.states().data();
  const int x0 = std::max(0, g.world_to_cell_x(std::min(p.x(), q.x()) - clearance));
  const int x1 = std::min(g.width - 1, g.world_to_cell_x(std::max(p.x(), q.x()) + clearance));
  const int y0 = std::max(0, g.world_to_cell_y(std::min(p.y(), q.y()) - clearance));
  const int y1 = std::min(g.height - 1, g.world_to_cell_y(std::max(p.y(), q.y()) + clearance));
  double limit2 = clearance * clearance;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (st[g.index(x, y)] == kOccupiedCell) limit2 = std::min(limit2, (g.cell_center(x, y) - p).squaredNorm());
  limit2 -= 1e-9;  // a line along a wall at the robot's own distance keeps it
  const Eigen::Vector2d d = q - p;
  const double len2 = d.squaredNorm();
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      if (st[g.index(x, y)] != kOccupiedCell) continue;
      const Eigen::Vector2d o = g.cell_center(x, y);
      const double t = len2 > 0.0 ? std::clamp((o - p).dot(d) / len2, 0.0, 1.0) : 0.0;
      if ((p + t * d - o).squaredNorm() < limit2) return false;
    }
  return true;
}

}  // namespace

void ControllerConfig::validate(Validator& check) const {
  check.ge("carrot_distance", carrot_distance, 0.0);
  check.ge("window_cells", window_cells, 3);
  check.require(window_cells % 2 == 1, "window_cells", Validator::str(window_cells), "must be odd");
  check.ge("avoid_weight", avoid_weight, 0.0);
  check.gt("avoid_sigma", avoid_sigma, 0.0);
  check.ge("goal_weight", goal_weight, 0.0);
  check.gt("goal_sigma", goal_sigma, 0.0);
  check.gt("k_turn", k_turn, 0.0);
  check.gt("k_slow", k_slow, 0.0);
  check.ge("local_minimum_cells2", local_minimum_cells2, 0.0);
  check.ge("goal_tolerance_cells", goal_tolerance_cells, 0.0);
  check.ge("bump_backoff_time", bump_backoff_time, 0.0);
  check.gt("bump_backoff_speed", bump_backoff_speed, 0.0);
  check.ge("guard_margin", guard_margin, 0.0);
  check.ge("wedge_window", wedge_window, 0.0);
  check.gt("wedge_radius", wedge_radius, 0.0);
  check.gt("wedge_blocked_share", wedge_blocked_share, 0.0);
  check.le("wedge_blocked_share", wedge_blocked_share, 1.0);
  check.gt("retreat_distance", retreat_distance, 0.0);
  check.require(retreat_history >= wedge_window, "retreat_history", Validator::str(retreat_history),
                "must be at least wedge_window (" + Validator::str(wedge_window) + " s): the track must hold the wedge's window");
}

Eigen::Vector2d choose_carrot(const OccupancyGrid& grid, const Pose2& pose, const std::vector<int>& path,
                              const ControllerConfig& config, double clearance) {
  const GridGeometry& g = grid.geometry();
  if (path.empty()) return pose.position();
  const Eigen::Vector2d p = pose.position();
  const int n = static_cast<int>(path.size());

  // the path may be a few steps old: resume from its cell nearest the robot
  const int nearest = static_cast<int>(nearest_path_cell(g, path, p));
  int last = nearest;
  double along = 0.0;
  for (int i = nearest + 1; i < n; ++i) {
    along += (g.cell_center(path[static_cast<std::size_t>(i)]) - g.cell_center(path[static_cast<std::size_t>(i - 1)])).norm();
    if (along > config.carrot_distance) break;
    last = i;
  }
  const int rx = g.world_to_cell_x(p.x()), ry = g.world_to_cell_y(p.y());
  for (int i = last; i >= nearest; --i) {
    const int c = path[static_cast<std::size_t>(i)];
    if (grid_line_of_sight(grid, rx, ry, g.cell_x(c), g.cell_y(c)) &&
        (clearance <= 0.0 || line_keeps_clear(grid, p, g.cell_center(c), clearance)))
      return g.cell_center(c);
  }
  return g.cell_center(path[static_cast<std::size_t>(std::min(nearest + 1, n - 1))]);
}

VelocityCommand unicycle_law(const Pose2& pose, const Eigen::Vector2d& direction, const ControllerConfig& config,
                             double v_max, double w_max) {
  VelocityCommand cmd;
  if (direction.x() == 0.0 && direction.y() == 0.0) return cmd;  // no direction: stand still
  const double alpha = wrap_angle(std::atan2(direction.y(), direction.x()) - pose.theta);
  cmd.w = std::clamp(config.k_turn * alpha, -w_max, w_max);
  cmd.v = v_max / (config.k_slow * std::abs(alpha) + 1.0);
  return cmd;
}

ControlOutput steer_to(const OccupancyGrid& grid, const Pose2& pose, const Eigen::Vector2d& goal,
                       const ControllerConfig& config, double v_max, double w_max) {
  const GridGeometry& g = grid.geometry();
  const std::uint8_t* st = grid.states().data();
  const int side = config.window_cells, half = side / 2;
  const int rx = g.world_to_cell_x(pose.x), ry = g.world_to_cell_y(pose.y);

  thread_local std::vector<double> po, pg, p;
  po.assign(static_cast<std::size_t>(side * side), 0.0);
  pg.resize(po.size());
  p.resize(po.size());

  // avoid obstacles: Gaussians of the occupied cells that can reach the window
  const double sigma_cells = config.avoid_sigma / g.resolution;
  const int reach = half + static_cast<int>(std::ceil(3.0 * sigma_cells));
  const std::vector<double>& gauss = gaussian_table(sigma_cells, 2 * (reach + half) * (reach + half));
  const int ox0 = std::max(0, rx - reach), ox1 = std::min(g.width - 1, rx + reach);
  const int oy0 = std::max(0, ry - reach), oy1 = std::min(g.height - 1, ry + reach);
  for (int oy = oy0; oy <= oy1; ++oy) {
    for (int ox = ox0; ox <= ox1; ++ox) {
      if (st[g.index(ox, oy)] != kOccupiedCell) continue;
      for (int j = 0; j < side; ++j) {
        const int ddy = ry - half + j - oy;
        for (int i = 0; i < side; ++i) {
          const int ddx = rx - half + i - ox;
          po[static_cast<std::size_t>(j * side + i)] += gauss[static_cast<std::size_t>(ddx * ddx + ddy * ddy)];
        }
      }
    }
  }

  // go to goal, in cell coordinates where cell ix has its centre at ix; the smallest d^2 is
  // factored out (normalisation ignores the scale) so a far goal does not underflow
  const double gx = (goal.x() - g.origin_x) / g.resolution - 0.5, gy = (goal.y() - g.origin_y) / g.resolution - 0.5;
  const double goal_sigma_cells = config.goal_sigma / g.resolution;
  double d2_min = std::numeric_limits<double>::infinity();
  for (int j = 0; j < side; ++j) {
    for (int i = 0; i < side; ++i) {
      const double ex = rx - half + i - gx, ey = ry - half + j - gy;
      const double d2 = ex * ex + ey * ey;
      pg[static_cast<std::size_t>(j * side + i)] = d2;
      d2_min = std::min(d2_min, d2);
    }
  }
  for (double& v : pg) v = -std::exp(-(v - d2_min) / (2.0 * goal_sigma_cells * goal_sigma_cells));

  normalise_to_unit_range(po);
  normalise_to_unit_range(pg);
  std::size_t arg_min = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    p[k] = config.avoid_weight * po[k] + config.goal_weight * pg[k];
    if (p[k] < p[arg_min]) arg_min = k;
  }
  const double p_max = *std::max_element(p.begin(), p.end());

  // weighted centroid of the minimum's 3x3 neighbourhood, relative to the window centre
  const int mi = static_cast<int>(arg_min) % side, mj = static_cast<int>(arg_min) / side;
  double wsum = 0.0, cx = 0.0, cy = 0.0;
  for (int j = std::max(0, mj - 1); j <= std::min(side - 1, mj + 1); ++j) {
    for (int i = std::max(0, mi - 1); i <= std::min(side - 1, mi + 1); ++i) {
      const double w = p_max - p[static_cast<std::size_t>(j * side + i)];
      wsum += w;
      cx += w * (i - half);
      cy += w * (j - half);
    }
  }
  const Eigen::Vector2d direction = wsum > 0.0 ? Eigen::Vector2d(cx / wsum, cy / wsum) : Eigen::Vector2d::Zero();

  ControlOutput out;
  out.carrot = goal;
  if (direction.squaredNorm() < config.local_minimum_cells2) {
    // stuck: stop but keep turning toward the goal, so a robot never freezes facing a wall
    out.local_minimum = true;
    out.command.w = unicycle_law(pose, goal - pose.position(), config, v_max, w_max).w;
  } else {
    out.command = unicycle_law(pose, direction, config, v_max, w_max);
  }
  return out;
}

ControlOutput follow_path(const OccupancyGrid& grid, const Pose2& pose, const std::vector<int>& path,
                          const ControllerConfig& config, double v_max, double w_max, double clearance) {
  ControlOutput out;
  if (path.empty()) {
    out.carrot = pose.position();
    out.goal_reached = true;
    return out;
  }
  const GridGeometry& g = grid.geometry();
  const Eigen::Vector2d end = g.cell_center(path.back());
  if ((end - pose.position()).norm() <= config.goal_tolerance_cells * g.resolution) {
    out.carrot = end;
    out.goal_reached = true;
    return out;
  }
  const Eigen::Vector2d carrot = choose_carrot(grid, pose, path, config, clearance);
  out = steer_to(grid, pose, carrot, config, v_max, w_max);
  out.carrot = carrot;
  if (out.local_minimum && config.pursue_carrot_at_minimum)
    out.command = unicycle_law(pose, carrot - pose.position(), config, v_max, w_max);
  return out;
}

}  // namespace explora

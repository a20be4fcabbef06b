// The footprint guard (controller.footprint_guard): a last look at the team's grid before a
// command goes to the motors. The potential field sums one Gaussian per occupied cell, so a long
// wall on one side outweighs a speck of clutter on the other and steers a square footprint's
// corner into the speck; the bumper then backs the robot off 0.1 m and the same field sends it in
// again. On the whole Willow floor (cost-utility, 10 robots, seed 2, 2026-12-21) one robot did
// that for 400 s by a table leg, failed every goal behind it three times and the team said `done`
// at 92 % explored. A ROS local planner checks its footprint against the costmap the same way.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "explora/controller.h"
#include "explora/geometry.h"
#include "explora/occupancy_grid.h"

namespace explora {

/// Signed distance (m) from `point` to the polygon's boundary: negative inside.
double signed_distance_to_polygon(const Eigen::Vector2d& point, const std::vector<Eigen::Vector2d>& polygon);

/// The clearance of `footprint` (robot frame) at `pose` against the occupied cells' centres of
/// the grid within `search_radius` (m) of the pose: the smallest signed distance, or
/// search_radius when there is none.
double footprint_clearance(const OccupancyGrid& grid, const Pose2& pose, const std::vector<Eigen::Vector2d>& footprint,
                           double search_radius);

/// What the guard did with a command.
enum class GuardAction { kPassed, kToTarget, kTurnInPlace, kReverse, kNoSafeMotion };

struct GuardedCommand {
  VelocityCommand command;
  GuardAction action = GuardAction::kPassed;
};

/// Checks `command` for the next `dt` seconds (unicycle motion, looked at half way and at the
/// end): it passes unless the footprint would come nearer than config.guard_margin to an occupied
/// cell's centre, or nearer than it already is where that is less (a robot by a wall may move
/// along it or away). A refused command is replaced by the first that passes of: the unicycle law
/// toward `target` (the carrot or the goal, when given) at full, half and a quarter of its speed;
/// turning in place toward it; reversing straight at controller.bump_backoff_speed, only with the
/// target behind the robot (or none: backing off from a target ahead would shuttle the robot before
/// the same gap). When none passes the command goes on unchanged (kNoSafeMotion) and the bumper
/// decides: the guard never holds a robot still (a robot standing before a door the grid shows
/// just wide enough was ended `stuck`).
GuardedCommand guard_command(const OccupancyGrid& grid, const Pose2& pose, const std::vector<Eigen::Vector2d>& footprint,
                             const VelocityCommand& command, const Eigen::Vector2d* target,
                             const ControllerConfig& config, double v_max, double w_max, double dt);

}  // namespace explora

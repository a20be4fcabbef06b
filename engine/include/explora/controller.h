// Path following (reference 2.0): a carrot on the path, then a reactive layer of Gaussian
// potentials (avoid obstacles + go to goal) on a small window around the robot, then a
// unicycle controller.
#pragma once

#include <vector>

#include "explora/geometry.h"
#include "explora/occupancy_grid.h"
#include "explora/validator.h"

namespace explora {

struct ControllerConfig {
  double carrot_distance = 1.5;   // m, farthest path point in sight chosen as carrot; typically 1.5
  int window_cells = 9;           // cells, side of the local potential window (odd); typically 9
  double avoid_weight = 35;       // weight of avoid-obstacles; typically 35
  double avoid_sigma = 0.3;       // m, its Gaussian width; typically 0.3
  double goal_weight = 35;        // weight of go-to-goal; typically 35
  double goal_sigma = 15;         // m, its Gaussian width; typically 15
  double k_turn = 0.9;            // K1: w = clamp(K1 * alpha); typically 0.9
  double k_slow = 6.0;            // K2: v = v_max / (K2 |alpha| + 1); typically 6
  double local_minimum_cells2 = 1.5;  // cells^2, |direction|^2 below: local minimum; typically 1.5
  double goal_tolerance_cells = 3;    // cells, a path is complete within this of its goal; typically 3
  double bump_backoff_time = 1.0;     // s, reversing after a blocked motion (bumper), 0 = off; typically 1
  double bump_backoff_speed = 0.1;    // m/s, speed of that reversing; typically 0.1
  bool pursue_carrot_at_minimum = true;  // on a local minimum, drive at the carrot (in sight) instead of standing; typically true
  bool footprint_guard = true;  // check each command's footprint against the grid before it goes out (motion_guard.h); false = the reference
  double guard_margin = 0.05;   // m, how near an occupied cell's centre a guarded motion may bring the footprint; typically 0.05
  double wedge_window = 10;     // s, blocked this long (see below) without leaving wedge_radius: wedged, back out along the track; 0 = off (the reference); typically 10
  double wedge_radius = 0.1;    // m, how far a wedged robot moved at most in the window; typically 0.1
  double wedge_blocked_share = 0.25;  // share of the window's steps blocked, at least; typically 0.25
  double retreat_distance = 3;  // m, farthest a wedged robot backs out along its track; typically 3
  double retreat_history = 120; // s, how much of its track a robot keeps for backing out; typically 120

  template <class V> void visit(V& v) {
    v.field("carrot_distance", carrot_distance, "m", "farthest path point in sight used as carrot");
    v.field("window_cells", window_cells, "cells", "side of the local potential window (odd)");
    v.field("avoid_weight", avoid_weight, "1", "weight of avoid-obstacles");
    v.field("avoid_sigma", avoid_sigma, "m", "Gaussian width of avoid-obstacles");
    v.field("goal_weight", goal_weight, "1", "weight of go-to-goal");
    v.field("goal_sigma", goal_sigma, "m", "Gaussian width of go-to-goal");
    v.field("k_turn", k_turn, "1/s", "turn gain K1");
    v.field("k_slow", k_slow, "1/rad", "slow-down gain K2");
    v.field("local_minimum_cells2", local_minimum_cells2, "cells^2", "local-minimum threshold");
    v.field("goal_tolerance_cells", goal_tolerance_cells, "cells", "path complete within this of the goal");
    v.field("bump_backoff_time", bump_backoff_time, "s", "reversing after a blocked motion (bumper); 0 = off");
    v.field("bump_backoff_speed", bump_backoff_speed, "m/s", "speed of the reversing after a bump");
    v.field("pursue_carrot_at_minimum", pursue_carrot_at_minimum, "1",
            "path following: on a local minimum drive at the carrot, in sight by construction (false = stop and turn, the reference)");
    v.field("footprint_guard", footprint_guard, "1",
            "refuse a command whose footprint would come within guard_margin of an occupied cell of the grid; drive at the carrot or turn instead (false = the reference)");
    v.field("guard_margin", guard_margin, "m", "footprint guard: nearest approach to an occupied cell's centre");
    v.field("wedge_window", wedge_window, "s",
            "a robot blocked on wedge_blocked_share of its steps this long without leaving wedge_radius is wedged and drives its own track backwards to where the grid leaves room to turn (0 = off, the reference)");
    v.field("wedge_radius", wedge_radius, "m", "wedge: farthest the robot moved in the window");
    v.field("wedge_blocked_share", wedge_blocked_share, "1", "wedge: share of the window's steps blocked, at least");
    v.field("retreat_distance", retreat_distance, "m", "wedge: farthest the robot backs out along its track");
    v.field("retreat_history", retreat_history, "s", "wedge: how much of its track the robot keeps for backing out");
  }
  void validate(Validator& check) const;
};

struct VelocityCommand {
  double v = 0.0;  // m/s
  double w = 0.0;  // rad/s
};

/// The outcome of one control step.
struct ControlOutput {
  VelocityCommand command;
  Eigen::Vector2d carrot = Eigen::Vector2d::Zero();  // world point steered at
  bool local_minimum = false;
  bool goal_reached = false;
};

/// Chooses the carrot: the farthest cell of `path` (cell indices, start to goal) that is in line
/// of sight of the robot over non-occupied cells, no more than carrot_distance ahead along the path.
/// With a clearance (m; the robot's passage_radius()) the straight line to it must also keep that
/// far from every occupied cell, or as far as the robot already is from its nearest one when that
/// is less (along a wall or away from it, never closer): a point robot's line of sight
/// past a wall's end sends a footprint into it (the whole Willow floor, 2026-12-20: a robot
/// scraped one wall end for 3,700 s).
Eigen::Vector2d choose_carrot(const OccupancyGrid& grid, const Pose2& pose, const std::vector<int>& path,
                              const ControllerConfig& config, double clearance = 0.0);

/// Steers toward `goal` (world point) with avoid-obstacles + go-to-goal potentials on the window.
ControlOutput steer_to(const OccupancyGrid& grid, const Pose2& pose, const Eigen::Vector2d& goal,
                       const ControllerConfig& config, double v_max, double w_max);

/// Unicycle law: alpha = angle(direction) - theta; w = clamp(K1 alpha); v = v_max / (K2 |alpha| + 1).
VelocityCommand unicycle_law(const Pose2& pose, const Eigen::Vector2d& direction, const ControllerConfig& config,
                             double v_max, double w_max);

/// Follows a path: carrot, then steer_to the carrot. goal_reached when within goal_tolerance_cells
/// of the path's last cell. On a local minimum of the potentials the robot drives straight at the
/// carrot (pursue_carrot_at_minimum): the carrot is in line of sight and on the planned path, and
/// a robot that only turned toward it would stand for ever once it faced it (seen on the whole
/// Willow floor in open space, 0.6 m from a wall: an obstacle field normalised to [0, 1] over the
/// window against a go-to-goal field that is almost flat there).
ControlOutput follow_path(const OccupancyGrid& grid, const Pose2& pose, const std::vector<int>& path,
                          const ControllerConfig& config, double v_max, double w_max, double clearance = 0.0);

}  // namespace explora

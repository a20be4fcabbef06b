// The two radii every strategy plans with, read from one place: the cramped-cell rule's
// (explora/clearance.h) and the frontier blacklist's around a goal reached or given up.
#pragma once

#include "explora/config.h"

namespace explora {

/// m: the robot's passage radius, or 0 where planner.path_cost.keep_clearance is off (the reference).
inline double planning_clearance(const TrialConfig& config) {
  return config.planner.path_cost.keep_clearance ? config.robot.passage_radius() : 0.0;
}

/// cells: one more than the goal tolerance, so that a goal reached blacklists the frontier cells
/// it was chosen for; also how far a cramped goal may move (and still blacklist its cluster's middle).
inline double goal_blacklist_radius_cells(const TrialConfig& config) { return config.controller.goal_tolerance_cells + 1.0; }

}  // namespace explora

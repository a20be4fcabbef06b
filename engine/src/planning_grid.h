// The grid the planner reads beside anchored submaps (GridConfig::control_obstacles): the team's
// anchored grid, except that a cell which a scan hit while the controller's plain grid showed it
// occupied is occupied too, until the plain grid's scans clear it ("kept") or for a time after
// its last hit ("recent", GridConfig::control_obstacle_time).
//
// Why: a cell of the anchored grid is the vote of every submap drawn over it. Where the laser
// sees thin walls or clutter (a few hits among many beams that pass), submaps drawn at slightly
// different drifts spread the hits over neighbouring cells while their misses add up, and the
// vote reads free: the planner sends robots into places the controller's grid and the world show
// blocked, and they bump there for hundreds of steps (MIT Stata basement, docs/slam.md). What the
// laser hit, drawn at the robot's estimate then, is what the plain grid says there. Forgetting
// such a cell after a minute brings the porous vote back where no robot looks, and robots shuttle
// between the gaps it opens; keeping it until the plain grid clears it costs what the plain grid
// costs: walls drawn at an older drift (docs/slam.md measures both). Like the obstacle layer of a
// ROS costmap.
//
// Kept up to date incrementally: the team grid's change log says which cells to copy again, and
// the overlaid cells are set and restored one by one. Runs on the trial's thread, in robot order.
#pragma once

#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

#include "explora/occupancy_grid.h"

namespace explora {

class PlanningGrid {
 public:
  /// Starts as a copy of `team`; obstacle_time (s) > 0, infinite for "kept".
  PlanningGrid(const OccupancyGrid& team, double obstacle_time);

  /// Brings the grid up to `team` and `control` at `time` (s), after this step's scans (each
  /// robot's traced cells, `scans`) and bumper contacts went into both; `control_changed` lists
  /// the control grid's cells whose state changed meanwhile (OccupancyGrid::take_changed).
  void update(const OccupancyGrid& team, const OccupancyGrid& control, const std::vector<std::vector<ScanCell>>& scans,
              const std::vector<int>& control_changed, double time);

  const OccupancyGrid& grid() const { return grid_; }
  /// Cells the control grid makes occupied now (where the team grid may say otherwise).
  int overlaid_cells() const { return overlaid_count_; }

 private:
  OccupancyGrid grid_;
  double obstacle_time_;
  std::uint64_t synced_;              // the team grid's stamp that grid_ follows
  std::vector<float> last_hit_;       // s, per cell: the control grid's last hit while occupied
  std::vector<std::uint8_t> overlaid_;  // per cell: occupied because of the control grid
  int overlaid_count_ = 0;
  std::deque<std::pair<float, int>> hits_;  // (time, cell), oldest first, to forget
  // scratch
  std::vector<CellRect> rects_;
  std::vector<AssignedCell> set_;
  std::vector<int> restore_;
};

}  // namespace explora

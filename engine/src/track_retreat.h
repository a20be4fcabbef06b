// Backing out of a wedge along the robot's own track (controller.wedge_window). A square robot
// in a gap narrower than its diagonal can drive along the gap but not turn in it; a controller
// that turns toward each new carrot, a guard that checks the turn against 10 cm cells and a
// bumper that tries small turns both ways keep it rocking in place for good (the whole Willow
// floor, hybrid, 3 robots, seed 4, 2026-12-25: two robots wedged in 0.70 m gaps for 7,800 s and
// the team ran to the step cap). The poses the robot came by are the one motion it knows the
// walls allow: each step of the track is one unicycle arc (robot.h, unicycle_step), and the same
// arc driven backwards returns the robot to the pose it left. So a wedged robot drives its track
// backwards, arc by arc, until it stands where the grid leaves room to turn.
#pragma once

#include <deque>
#include <vector>

#include <Eigen/Core>

#include "explora/controller.h"
#include "explora/geometry.h"
#include "explora/occupancy_grid.h"

namespace explora {

class TrackRetreat {
 public:
  TrackRetreat(const ControllerConfig& config, double dt, double v_max, double w_max);

  /// Once a step, after the motion: the estimated pose reached and whether the bumper felt the
  /// motion blocked. Ends a retreat whose arc was blocked (another robot on the track, a pose
  /// estimate that moved): the bumper has the robot then.
  void observe(const Pose2& pose, bool blocked);
  /// Whether the robot is wedged: in the last wedge_window seconds blocked on at least
  /// wedge_blocked_share of its steps without leaving wedge_radius of where the window began.
  bool wedged() const;
  /// Starts a retreat from a wedge: the arcs of the track, newest first, back to the first pose
  /// beyond wedge_radius where every occupied cell's centre of `grid` is farther than the
  /// footprint's reach plus guard_margin and half a cell (room to turn whatever the grid's cells
  /// hide), or retreat_distance along the track, or the track's start, or a jump in it (a SLAM
  /// correction, which no arc drives). Returns the distance it will drive (m); 0: none started.
  double start(const OccupancyGrid& grid, const std::vector<Eigen::Vector2d>& footprint);
  bool active() const { return !arcs_.empty(); }
  /// The command of the retreat's next arc (only while active()).
  VelocityCommand command();

 private:
  double dt_, v_max_, w_max_;
  int window_steps_;       // wedge_window in steps (0: the detector is off)
  int blocked_needed_;     // steps of the window blocked, at least
  double wedge_radius_, retreat_distance_, guard_margin_;
  std::size_t history_steps_;
  std::deque<Pose2> track_;      // estimated poses, oldest first
  std::deque<bool> blocked_;     // the bumper's word on the last window_steps_ motions
  int blocked_in_window_ = 0;
  std::vector<VelocityCommand> arcs_;  // the retreat's commands, the next last
  std::size_t resume_size_ = 0;        // the track's length once the retreat is driven
  bool commanded_ = false;             // a retreat command went out last step
};

}  // namespace explora

// The bumper of a simulated robot (controller.bump_backoff_*): after a blocked forward motion the
// robot reverses for a while, so a square footprint pressed against a wall, which can neither
// drive on nor turn in place (its corners sweep into the wall), is not pinned there. When the
// reverse is blocked too (a wall behind as well, or a heading into the wall the robot lies along)
// the robot is pinned: it stops backing off and, until a motion goes through whole, slides, i.e.
// keeps the drive of a blocked motion without its turn where the walls allow that, else takes the
// first of a fixed list of escapes (reversing while turning, creeping on while turning, turning in
// place) that goes through. Without the escapes a robot
// wedged between two specks of clutter, facing its carrot, stood there for 1,500 s (the whole
// Willow floor, 3 robots, seed 2, 2026-12-20): every motion the controller chose was blocked.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "explora/controller.h"
#include "explora/geometry.h"
#include "explora/world.h"

namespace explora {

class Bumper {
 public:
  /// escape_turn_rate: rad/s of the escapes' turns (the robot's w_max).
  Bumper(double backoff_time, double backoff_speed, double escape_turn_rate, double dt);

  /// The command to execute next: the reverse while backing off, else the planned one.
  VelocityCommand command(const VelocityCommand& planned);
  /// Moves the robot by `command` over dt as far as the walls allow (World::move_footprint, and
  /// the slide when pinned) and starts or ends a back-off. `blocked`: the whole motion was
  /// refused (a collision).
  Pose2 move(const World& world, const std::vector<Eigen::Vector2d>& footprint, const Pose2& from,
             const VelocityCommand& command, bool& blocked);
  bool pinned() const { return pinned_; }
  /// Drops a pending back-off: the next command goes out as planned (a retreat along the track,
  /// track_retreat.h, drives arcs the straight reverse would leave).
  void cancel_backoff() {
    steps_left_ = 0;
    reversing_ = false;
  }

 private:
  int backoff_steps_;
  double backoff_speed_;
  double escape_turn_rate_;
  double dt_;
  int steps_left_ = 0;
  bool reversing_ = false;  // the command last given was the back-off's reverse
  bool pinned_ = false;
};

}  // namespace explora

// The bumper of a simulated robot (controller.bump_backoff_*): after a blocked forward motion the
// robot reverses for a while, so a square footprint pressed against a wall, which can neither
// drive on nor turn in place (its corners sweep into the wall), is not pinned there.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "explora/controller.h"
#include "explora/geometry.h"
#include "explora/world.h"

namespace explora {

class Bumper {
 public:
  Bumper(double backoff_time, double backoff_speed, double dt);

  /// The command to execute next: the reverse while backing off, else the planned one.
  VelocityCommand command(const VelocityCommand& planned);
  /// Moves the robot by `command` over dt as far as the walls allow (World::move_footprint) and
  /// starts a back-off after a blocked forward motion. `blocked`: the whole motion was refused.
  Pose2 move(const World& world, const std::vector<Eigen::Vector2d>& footprint, const Pose2& from,
             const VelocityCommand& command, bool& blocked);

 private:
  int backoff_steps_;
  double backoff_speed_;
  double dt_;
  int steps_left_ = 0;
};

}  // namespace explora

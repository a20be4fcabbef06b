#include "bumper.h"

#include <cmath>

namespace explora {

Bumper::Bumper(double backoff_time, double backoff_speed, double dt)
    : backoff_steps_(static_cast<int>(std::ceil(backoff_time / dt))), backoff_speed_(backoff_speed), dt_(dt) {}

VelocityCommand Bumper::command(const VelocityCommand& planned) {
  if (steps_left_ == 0) return planned;
  --steps_left_;
  return {-backoff_speed_, 0.0};
}

Pose2 Bumper::move(const World& world, const std::vector<Eigen::Vector2d>& footprint, const Pose2& from,
                   const VelocityCommand& command, bool& blocked) {
  const Pose2 to = world.move_footprint(from, command.v, command.w, dt_, footprint, blocked);
  if (blocked && command.v >= 0.0) steps_left_ = backoff_steps_;
  return to;
}

}  // namespace explora

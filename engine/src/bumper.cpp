#include "bumper.h"

#include <cmath>

namespace explora {

Bumper::Bumper(double backoff_time, double backoff_speed, double dt)
    : backoff_steps_(static_cast<int>(std::ceil(backoff_time / dt))), backoff_speed_(backoff_speed), dt_(dt) {}

VelocityCommand Bumper::command(const VelocityCommand& planned) {
  reversing_ = steps_left_ > 0;
  if (!reversing_) return planned;
  --steps_left_;
  return {-backoff_speed_, 0.0};
}

Pose2 Bumper::move(const World& world, const std::vector<Eigen::Vector2d>& footprint, const Pose2& from,
                   const VelocityCommand& command, bool& blocked) {
  const Pose2 to = world.move_footprint(from, command.v, command.w, dt_, footprint, blocked);
  if (!blocked) {
    pinned_ = false;
    return to;
  }
  const bool stayed = to.x == from.x && to.y == from.y;
  if (reversing_ && stayed) {
    // blocked ahead and behind: backing off cannot help
    pinned_ = true;
    steps_left_ = 0;
    return to;
  }
  if (pinned_) {
    if (!stayed) return to;  // it could turn
    bool drive_blocked = false;
    return world.move_footprint(from, command.v, 0.0, dt_, footprint, drive_blocked);
  }
  if (command.v >= 0.0) steps_left_ = backoff_steps_;
  return to;
}

}  // namespace explora

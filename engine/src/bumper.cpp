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
  // a blocked motion moves the robot nowhere (World::move_footprint: at most a turn in place)
  if (reversing_) {
    // blocked behind as well as ahead: backing off cannot help
    pinned_ = true;
    steps_left_ = 0;
    return to;
  }
  if (pinned_) {
    // slide: the drive without the turn, as far as the walls allow
    bool drive_blocked = false;
    return world.move_footprint(from, command.v, 0.0, dt_, footprint, drive_blocked);
  }
  if (command.v >= 0.0) steps_left_ = backoff_steps_;
  return to;
}

}  // namespace explora

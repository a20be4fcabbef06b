#include "bumper.h"

#include <cmath>

namespace explora {

Bumper::Bumper(double backoff_time, double backoff_speed, double escape_turn_rate, double dt)
    : backoff_steps_(static_cast<int>(std::ceil(backoff_time / dt))),
      backoff_speed_(backoff_speed),
      escape_turn_rate_(escape_turn_rate),
      dt_(dt) {}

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
    const Pose2 slid = world.move_footprint(from, command.v, 0.0, dt_, footprint, drive_blocked);
    if (!drive_blocked) return slid;
    // else the first escape that goes through: the ones that move the robot first (a turn in
    // place alone can swing it back and forth in its wedge for ever), reversing away from the
    // side the command turned to first; then the same at half and a quarter of the speeds (a
    // square robot jammed diagonally in a corridor has room only for small motions)
    const double turn = (command.w < 0.0 ? -1.0 : 1.0) * escape_turn_rate_, back = backoff_speed_;
    const VelocityCommand escapes[] = {{-back, -turn}, {-back, turn}, {back, turn}, {back, -turn}, {0.0, turn}, {0.0, -turn}};
    for (const double scale : {1.0, 0.5, 0.25})
      for (const VelocityCommand& e : escapes) {
        bool escape_blocked = false;
        const Pose2 moved = world.move_footprint(from, scale * e.v, scale * e.w, dt_, footprint, escape_blocked);
        if (!escape_blocked) return moved;
      }
    return to;
  }
  if (command.v >= 0.0) steps_left_ = backoff_steps_;
  return to;
}

}  // namespace explora

#include "explora/comms.h"

#include <cassert>
#include <cmath>

namespace explora {

void CommsConfig::validate(Validator& check) const {
  check.ge("range", range, 0.0);
  check.in_range("loss_probability", loss_probability, 0.0, 1.0);
}

Comms::Comms(const CommsConfig& config, int robots, Rng rng)
    : config_(config), rng_(rng), inbox_(static_cast<std::size_t>(robots)) {}

void Comms::send(Message message) {
  assert(message.from >= 0 && message.from < static_cast<int>(inbox_.size()));
  sent_log_.push_back(message);
  outbox_.push_back(std::move(message));
}

void Comms::deliver(const std::vector<Pose2>& true_poses) {
  for (auto& box : inbox_) box.clear();
  for (const Message& m : outbox_) {
    for (int r = 0; r < static_cast<int>(inbox_.size()); ++r) {
      if (r == m.from || (m.to >= 0 && m.to != r)) continue;
      if (config_.range > 0.0) {
        const double d = std::hypot(true_poses[r].x - true_poses[m.from].x, true_poses[r].y - true_poses[m.from].y);
        if (d > config_.range) continue;
      }
      // one draw per delivery, in a fixed order, keeps losses reproducible
      if (config_.loss_probability > 0.0 && rng_.uniform() < config_.loss_probability) continue;
      inbox_[r].push_back(m);
    }
  }
  outbox_.clear();
}

std::vector<Message> Comms::take_sent() {
  std::vector<Message> out;
  out.swap(sent_log_);
  return out;
}

}  // namespace explora

// The team's communication model. Perfect global broadcast by default (the original tool);
// a range limit and a loss probability are options. Messages sent during step k are delivered at
// step k+1, so no robot's decision depends on the order robots are processed in.
#pragma once

#include <string>
#include <vector>

#include "explora/geometry.h"
#include "explora/rng.h"
#include "explora/validator.h"

namespace explora {

struct CommsConfig {
  double range = 0.0;             // m, largest sender-receiver distance; 0 = unlimited (default)
  double loss_probability = 0.0;  // probability that one delivery is lost; typically 0

  template <class V> void visit(V& v) {
    v.field("range", range, "m", "largest sender-receiver distance, 0 = unlimited");
    v.field("loss_probability", loss_probability, "1", "probability a delivery is lost");
  }
  void validate(Validator& check) const;
};

struct Message {
  int from = -1;
  int to = -1;               // -1 = broadcast
  std::string type;          // DEST, AUCTION, BID, WINNER, END, ...
  std::vector<double> values;
  int sent_step = 0;
};

class Comms {
 public:
  Comms(const CommsConfig& config, int robots, Rng rng);
  /// Queues a message for delivery at the next step.
  void send(Message message);
  /// Moves queued messages into the receivers' inboxes, applying range and loss at the senders'
  /// and receivers' true positions (the channel is physical).
  void deliver(const std::vector<Pose2>& true_poses);
  /// The messages delivered to robot r at the last deliver() (cleared by the next one).
  const std::vector<Message>& inbox(int robot) const { return inbox_[robot]; }
  /// Messages sent since the last take_sent() (recorded as events).
  std::vector<Message> take_sent();

 private:
  CommsConfig config_;
  Rng rng_;
  std::vector<Message> outbox_;
  std::vector<Message> sent_log_;
  std::vector<std::vector<Message>> inbox_;
};

}  // namespace explora

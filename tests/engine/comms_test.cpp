#include "explora/comms.h"

#include <gtest/gtest.h>

namespace explora {
namespace {

TEST(Comms, BroadcastReachesEveryOtherRobotNextStep) {
  Comms comms(CommsConfig{}, 3, Rng(1));
  comms.send({0, -1, "DEST", {1.0, 2.0}, 5});
  EXPECT_TRUE(comms.inbox(1).empty());  // not before deliver()
  const std::vector<Pose2> poses{{0, 0, 0}, {100, 0, 0}, {0, 100, 0}};
  comms.deliver(poses);
  EXPECT_TRUE(comms.inbox(0).empty());  // not to the sender
  ASSERT_EQ(comms.inbox(1).size(), 1u);
  ASSERT_EQ(comms.inbox(2).size(), 1u);
  EXPECT_EQ(comms.inbox(2)[0].values[1], 2.0);
  comms.deliver(poses);
  EXPECT_TRUE(comms.inbox(1).empty());  // delivered once
  EXPECT_EQ(comms.take_sent().size(), 1u);
  EXPECT_TRUE(comms.take_sent().empty());
}

TEST(Comms, DirectMessageAndRangeLimit) {
  CommsConfig config;
  config.range = 10.0;
  Comms comms(config, 3, Rng(1));
  comms.send({0, 2, "BID", {}, 0});
  comms.send({0, -1, "END", {}, 0});
  comms.deliver({{0, 0, 0}, {5, 0, 0}, {20, 0, 0}});
  ASSERT_EQ(comms.inbox(1).size(), 1u);  // the broadcast only; the BID was for robot 2
  EXPECT_EQ(comms.inbox(1)[0].type, "END");
  EXPECT_TRUE(comms.inbox(2).empty());   // out of range
}

TEST(Comms, LossProbabilityDropsAboutThatShare) {
  CommsConfig config;
  config.loss_probability = 0.3;
  Comms comms(config, 2, Rng(7));
  int received = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    comms.send({0, -1, "X", {}, i});
    comms.deliver({{0, 0, 0}, {1, 0, 0}});
    received += static_cast<int>(comms.inbox(1).size());
  }
  // binomial std-dev sqrt(n p q) = 65 messages; 5 sigma
  EXPECT_NEAR(received, 0.7 * n, 5 * 65);
}

TEST(Comms, ConfigValidation) {
  CommsConfig c;
  c.loss_probability = 1.5;
  Validator check;
  c.validate(check);
  ASSERT_EQ(check.issues().size(), 1u);
  EXPECT_EQ(check.issues()[0].field, "loss_probability");
}

}  // namespace
}  // namespace explora

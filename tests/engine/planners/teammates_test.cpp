// A robot that reaches no frontier while a teammate still explores waits for what that one
// reveals (issue 18, item 2): its place, not the team's map, may be why it reaches none (a
// passage too tight from where it stands). The team ends only when no robot reaches a frontier.
// For every strategy: the deliberative ones through their base, reactive through its escape,
// hybrid through its zero-value trees.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "crafted_world.h"
#include "every_strategy.h"

namespace explora {
namespace {

using testing::CraftedTeam;
using testing::steps_to_finish;

// robot 0 shut in the closed room (its grid has frontiers, none it can reach from there)
const Pose2 kShutIn{11.5, 2.0, 0.0};
const Pose2 kShutInToo{12.5, 3.0, 0.0};
const Pose2 kInTheCorridor{5.0, 6.0, 0.0};

class TeammatesTest : public ::testing::TestWithParam<std::string> {
 protected:
  TrialConfig config() const {
    TrialConfig c;
    c.planner.name = GetParam();
    return c;
  }
};

TEST_P(TeammatesTest, ARobotThatReachesNoFrontierWaitsWhileATeammateExplores) {
  // robot 0 plans first, and must not end the exploration before robot 1 has planned. 55 steps
  // (27.5 s): hybrid's third zero-value tree is at step 30; neither robot moves.
  CraftedTeam team(config(), testing::corridor_and_closed_room(), {kShutIn, kInTheCorridor});
  int waits = 0, ends = 0;
  for (int k = 0; k < 55; ++k)
    for (const Event& e : team.step()) {
      ends += e.type == "END";
      if (e.type == "WAITING" && e.robot == 0) {
        ++waits;
        const std::string reason = nlohmann::json::parse(e.data_json).value("reason", "");
        EXPECT_NE(reason.find("teammates exploring"), std::string::npos) << reason;
      }
      EXPECT_FALSE(e.type == "WAITING" && e.robot == 1) << "robot 1 reaches frontiers: " << e.data_json;
    }
  EXPECT_EQ(ends, 0);
  EXPECT_FALSE(team.planner->finished());
  EXPECT_GE(waits, 1);
  EXPECT_FALSE(team.directives[0].has_goal) << "a waiting robot has no goal";
  EXPECT_EQ(team.directives[0].mode, RobotDirective::Mode::kIdle) << "a waiting robot stands";
}

TEST_P(TeammatesTest, TheTeamEndsWhenNoRobotReachesAFrontier) {
  CraftedTeam alone(config(), testing::corridor_and_closed_room(), {kShutIn});
  EXPECT_GE(steps_to_finish(alone, 100), 0) << "one robot with nothing to reach ends";
  // two shut in: nothing to wait for. Not always as soon as one robot: the reactive ones steer
  // away from each other (avoid robots) until the stall watch sees they do not move (10 s)
  CraftedTeam both(config(), testing::corridor_and_closed_room(), {kShutIn, kShutInToo});
  EXPECT_GE(steps_to_finish(both, 100), 0) << "two robots shut in";
  int ends = 0;
  for (const Event& e : both.events) ends += e.type == "END";
  EXPECT_EQ(ends, 1);
}

INSTANTIATE_TEST_SUITE_P(Strategies, TeammatesTest, testing::every_strategy(), testing::StrategyTestName());

}  // namespace
}  // namespace explora

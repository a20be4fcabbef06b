// Planner::resume (issue 18, item 2): where a team would end `done`, the trial may change the
// team's map under the planner (bumper contacts that the laser reads free go back to it,
// grid.release_contacts) and ask it to go on. For every strategy: a robot shut in a closed room
// ends the team; a door opened in the room's wall and resume() send it through; resumed on the
// same map, the team ends again at once. The END sent before the resume is void.
#include <gtest/gtest.h>

#include <string>

#include "crafted_world.h"
#include "every_strategy.h"

namespace explora {
namespace {

using testing::CraftedTeam;
using testing::steps_to_finish;

const Pose2 kShutIn{11.5, 2.0, 0.0};  // in the closed room (x 10..13 m, y 0.5..3.5 m)

class ResumeTest : public ::testing::TestWithParam<std::string> {
 protected:
  CraftedTeam shut_in_team() const {
    TrialConfig c;
    c.planner.name = GetParam();
    return CraftedTeam(c, testing::corridor_and_closed_room(), {kShutIn});
  }
};

TEST_P(ResumeTest, ARobotGoesThroughADoorThatOpenedAfterTheTeamEnded) {
  CraftedTeam team = shut_in_team();
  ASSERT_GE(steps_to_finish(team, 100), 0);
  ASSERT_TRUE(team.planner->stuck_reason().empty()) << "nothing left it could reach: done";
  // a door of 1.2 m in the room's upper wall (row 35) onto the unknown between it and the corridor
  const GridGeometry& g = team.grid.geometry();
  for (int x = 110; x <= 121; ++x) team.grid.set_state(g.index(x, 35), CellState::kFree);
  ASSERT_TRUE(team.planner->resume(team.step_number - 1));
  EXPECT_FALSE(team.planner->finished());
  bool goal_beyond = false;
  for (int k = 0; k < 40 && !goal_beyond; ++k) {
    team.step();
    ASSERT_FALSE(team.planner->finished()) << "step " << k << ": the END before the resume is void";
    const RobotDirective& d = team.directives[0];
    goal_beyond = d.mode != RobotDirective::Mode::kIdle && (!d.has_goal || d.goal.y() > 3.3);
  }
  EXPECT_TRUE(goal_beyond) << "the robot sets off toward the door";
}

TEST_P(ResumeTest, ResumedOnTheSameMapTheTeamEndsAgainAtOnce) {
  CraftedTeam team = shut_in_team();
  ASSERT_GE(steps_to_finish(team, 100), 0);
  ASSERT_TRUE(team.planner->resume(team.step_number - 1));
  EXPECT_EQ(steps_to_finish(team, 100), 0) << "every robot plans again at the next step and finds nothing";
  int ends = 0;
  for (const Event& e : team.events) ends += e.type == "END";
  EXPECT_EQ(ends, 2);
}

INSTANTIATE_TEST_SUITE_P(Strategies, ResumeTest, testing::every_strategy(), testing::StrategyTestName());

// a strategy that cannot go on says so, and stays finished
TEST(Resume, APlannerThatCannotGoOnStaysFinished) {
  struct Ends : Planner {
    void plan(const TeamView&, Comms&, std::vector<RobotDirective>&, std::vector<Event>&) override {}
    bool finished() const override { return true; }
  } ends;
  EXPECT_FALSE(ends.resume(10));
  EXPECT_TRUE(ends.finished());
}

}  // namespace
}  // namespace explora

// Coordinated (reference 2.4): robots starting together spread over frontiers at least d_l apart,
// through their DEST broadcasts or through the sequential team assignment; and whole trials.
#include <gtest/gtest.h>

#include "explora/planners/coordinated.h"
#include "crafted_world.h"

namespace explora {
namespace {

using testing::CraftedTeam;

// two robots 0.5 m apart, both nearer frontier A (x = 2 m) than frontier B (x = 26 m), 24 m apart
CraftedTeam two_robots(const std::string& assignment, bool replan_on_conflict) {
  TrialConfig c;
  c.planner.name = "coordinated";
  c.planner.settings<CoordinatedConfig>().assignment = assignment;
  c.planner.settings<CoordinatedConfig>().replan_on_conflict = replan_on_conflict;
  return CraftedTeam(c, testing::crafted_corridor(false), {Pose2{5.0, 6.0, 0.0}, Pose2{5.5, 6.0, 0.0}});
}

double goal_separation(const CraftedTeam& team) {
  EXPECT_TRUE(team.directives[0].has_goal && team.directives[1].has_goal);
  return (team.directives[0].goal - team.directives[1].goal).norm();
}

TEST(Coordinated, RobotsStartingTogetherPickFrontiersAtLeastDlApart) {
  CraftedTeam team = two_robots("greedy", true);
  const double dl = team.config.planner.settings<CoordinatedConfig>().influence_radius;
  // step 0: nobody has heard a DEST yet, both take the nearer frontier
  team.step();
  EXPECT_LT(team.directives[0].goal.x(), 3.0);
  EXPECT_LT(team.directives[1].goal.x(), 3.0);
  int dests = 0;
  for (const Message& m : team.sent) dests += m.type == "DEST";
  EXPECT_EQ(dests, 2);
  // step 1: robot 1 hears robot 0's goal within d_l of its own and replans away from it
  team.step();
  EXPECT_LT(team.directives[0].goal.x(), 3.0);
  EXPECT_GT(team.directives[1].goal.x(), 25.0);
  EXPECT_GE(goal_separation(team), dl);
  // its plan records the repulsion of A: U(A) = (2 - 1 + d/d_l)/2 < U(B) = 1
  bool conflict = false;
  for (const Event& e : team.events) conflict = conflict || (e.type == "CONFLICT" && e.robot == 1);
  EXPECT_TRUE(conflict);
  // and it stays settled: robot 0 does not move away in turn
  for (int k = 0; k < 5; ++k) team.step();
  EXPECT_GE(goal_separation(team), dl);
}

TEST(Coordinated, WithoutConflictReplanningBothKeepTheNearFrontierUntilTheirPeriod) {
  // the original tool's behaviour when robots plan at the same instant
  CraftedTeam team = two_robots("greedy", false);
  for (int k = 0; k < 5; ++k) team.step();
  EXPECT_LT(goal_separation(team), 1.0);
  // at the next period each robot sees the other's goal at A: with both replanning at the same
  // instant they both flee A together, which is why conflicts are resolved by robot number
  const int period_steps = static_cast<int>(team.config.planner.replanning_period / team.config.simulation.dt);
  while (team.step_number <= period_steps) team.step();
  EXPECT_GT(team.directives[0].goal.x(), 25.0);
  EXPECT_GT(team.directives[1].goal.x(), 25.0);
}

TEST(Coordinated, SequentialAssignmentSpreadsTheTeamAtOnce) {
  CraftedTeam team = two_robots("sequential", true);
  team.step();
  EXPECT_GE(goal_separation(team), team.config.planner.settings<CoordinatedConfig>().influence_radius);
  // robot 0 is the nearer to A, so (0, A) is the first pick; A's influence then leaves B to robot 1
  EXPECT_LT(team.directives[0].goal.x(), 3.0);
  EXPECT_GT(team.directives[1].goal.x(), 25.0);
}

TEST(Coordinated, RejectsAnUnknownAssignment) {
  TrialConfig c;
  c.planner.settings<CoordinatedConfig>().assignment = "hungarian";
  EXPECT_THROW(validate_config(c), InputError);
}

TEST(Coordinated, ExploresSmallAloneAndInATeam) {
  for (const char* slam : {"none", "ekf"})
    for (int robots : {1, 3}) testing::expect_explores_small("coordinated", robots, slam);
}

TEST(Coordinated, SequentialExploresSmallInATeam) {
  TrialConfig c;
  c.planner.name = "coordinated";
  c.planner.settings<CoordinatedConfig>().assignment = "sequential";
  c.robots = 3;
  const Scenario scenario = load_scenario("small");
  apply_scenario_defaults(c, scenario);
  const TrialResult r = run_trial(scenario, c);
  EXPECT_EQ(r.termination, "done") << r.reason;
  EXPECT_GE(r.metrics.explored_fraction, 0.9);
}

}  // namespace
}  // namespace explora

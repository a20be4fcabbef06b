// Cost-utility (reference 2.2): the choice between a near frontier with little unknown space
// behind it and a far one with much, as lambda changes; and whole trials on `small`.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "explora/planners/cost_utility.h"
#include "crafted_world.h"
#include "explora/frontier.h"

namespace explora {
namespace {

using testing::CraftedTeam;

// the goal robot 0 takes on the crafted corridor, standing 4 m from frontier A and 20 m from B
Eigen::Vector2d goal_with(double lambda, nlohmann::json* terms = nullptr) {
  TrialConfig c;
  c.planner.name = "cost-utility";
  c.planner.settings<CostUtilityConfig>().cost_weight = lambda;
  CraftedTeam team(c, testing::crafted_corridor(false), {Pose2{6.0, 6.0, 0.0}});
  const std::vector<Event> events = team.step();
  EXPECT_TRUE(team.directives[0].has_goal);
  for (const Event& e : events)
    if (e.type == "PLAN" && terms) *terms = nlohmann::json::parse(e.data_json)["terms"];
  return team.directives[0].goal;
}

TEST(CostUtility, SwitchesFromTheNearerToTheRicherFrontierAsLambdaFalls) {
  nlohmann::json near_terms, far_terms;
  // the reference's lambda 0.5: the pocket's few unknown cells win on cost
  const Eigen::Vector2d near_goal = goal_with(0.5, &near_terms);
  EXPECT_LT(near_goal.x(), 3.0);
  // a light cost weight: the wide unknown area behind the far frontier wins
  const Eigen::Vector2d far_goal = goal_with(0.05, &far_terms);
  EXPECT_GT(far_goal.x(), 25.0);
  // the terms recorded with the plan: the far frontier is the costliest target, so C = 1, and its
  // utility is far above the pocket's (at most 31 x 15 cells over pi 80^2 = 0.023)
  EXPECT_DOUBLE_EQ(far_terms["cost"].get<double>(), 1.0);
  EXPECT_LT(near_terms["cost"].get<double>(), 0.5);
  EXPECT_LE(near_terms["utility"].get<double>(), 31.0 * 15.0 / (kPi * 80.0 * 80.0) + 1e-12);
  EXPECT_GT(far_terms["utility"].get<double>(), 5.0 * near_terms["utility"].get<double>());
  // no weight on utility and no weight on cost: the score is the utility alone, so the far one
  EXPECT_GT(goal_with(0.0).x(), 25.0);
}

TEST(CostUtility, ATargetInTheRobotsRowIsACandidate) {
  // the original's skip test (x != rx && y != ry) dropped every target sharing the robot's row or
  // column; with frontier B walled off, the only target lies in the robot's row
  OccupancyGrid grid = testing::crafted_corridor(false);
  const GridGeometry& g = grid.geometry();
  for (int y = 49; y <= 71; ++y) grid.set_state(g.index(261, y), CellState::kOccupied);
  const auto clusters = cluster_frontiers(grid, find_frontier_cells(grid), 6);
  ASSERT_EQ(clusters.size(), 1u);
  const Eigen::Vector2d a = g.cell_center(clusters[0].representative);
  TrialConfig c;
  c.planner.name = "cost-utility";
  CraftedTeam team(c, std::move(grid), {Pose2{10.05, a.y(), 0.0}});
  team.step();
  EXPECT_FALSE(team.planner->finished());
  ASSERT_TRUE(team.directives[0].has_goal);
  EXPECT_NEAR((team.directives[0].goal - a).norm(), 0.0, 1e-9);
}

TEST(CostUtility, RejectsBadWeights) {
  TrialConfig c;
  c.planner.settings<CostUtilityConfig>().utility_radius = 0.0;
  EXPECT_THROW(validate_config(c), InputError);
}

TEST(CostUtility, ExploresSmallAloneAndInATeam) {
  for (const char* slam : {"none", "ekf"})
    for (int robots : {1, 3}) testing::expect_explores_small("cost-utility", robots, slam);
}

}  // namespace
}  // namespace explora

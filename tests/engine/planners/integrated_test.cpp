// The integrated strategy (reference 2.6): an uncertain robot prefers the destination with
// mapped landmarks in range, a well-localised one the cheaper destination; whole trials.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

#include "explora/config.h"
#include "explora/planner.h"
#include "explora/planners/integrated.h"
#include "explora/trial.h"

#include "crafted_world.h"

namespace explora {
namespace {

// 12 m x 6 m, known free except two unknown strips (x < 1 m and x >= 11 m): two frontiers
OccupancyGrid two_frontier_grid() {
  GridGeometry g;
  g.resolution = 0.1;
  g.width = 120;
  g.height = 60;
  OccupancyGrid grid(g, GridConfig{});
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      grid.set_state(g.index(x, y), x < 10 || x >= 110 ? CellState::kUnknown : CellState::kFree);
  return grid;
}

// well-mapped landmarks near the west frontier only (more than 5 m from the east one)
std::vector<LandmarkEstimate> west_landmarks() {
  std::vector<LandmarkEstimate> out;
  int id = 0;
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(1.5, 0.5), Eigen::Vector2d(1.5, 5.5), Eigen::Vector2d(3.0, 0.5),
                                  Eigen::Vector2d(3.0, 5.5)}) {
    LandmarkEstimate l;
    l.id = id++;
    l.position = {p.x(), p.y(), 1.0};
    l.covariance = Eigen::Matrix3d::Identity() * 1e-4;
    out.push_back(l);
  }
  return out;
}

// the x of the goal the planner chooses for a robot at (6.4, 3) with the given pose covariance
double chosen_goal_x(const Eigen::Matrix3d& covariance, nlohmann::json* terms = nullptr) {
  const OccupancyGrid grid = two_frontier_grid();
  TrialConfig c;
  c.planner.name = "integrated";
  auto planner = make_planner(c);
  TeamEstimate est;
  est.poses = {{6.4, 3.0, 0.0}};
  est.pose_covariances = {covariance};
  est.landmarks = west_landmarks();
  std::vector<ControlOutput> control(1);
  TeamView view;
  view.step = 1;
  view.time = 0.5;
  view.config = &c;
  view.grid = &grid;
  view.estimate = &est;
  view.last_control = &control;
  Comms comms(CommsConfig{}, 1, Rng(1));
  std::vector<RobotDirective> directives(1);
  std::vector<Event> events;
  planner->plan(view, comms, directives, events);
  for (const Event& e : events)
    if (e.type == "PLAN") {
      if (terms) *terms = nlohmann::json::parse(e.data_json)["terms"];
      return nlohmann::json::parse(e.data_json)["goal"][0].get<double>();
    }
  ADD_FAILURE() << "no plan";
  return 0.0;
}

TEST(Integrated, WhenUncertainPrefersMappedLandmarksInRange) {
  nlohmann::json certain_terms, uncertain_terms;
  // well localised: the localisation term is ~0 and the nearer east frontier wins
  const double certain = chosen_goal_x(Eigen::Vector3d(1e-8, 1e-8, 1e-8).asDiagonal(), &certain_terms);
  EXPECT_GT(certain, 10.0) << certain_terms.dump();
  EXPECT_LT(certain_terms["loc"].get<double>(), 0.01);
  // uncertain: the landmarks would localise it far better than now, at the west frontier
  const double uncertain = chosen_goal_x(Eigen::Vector3d(0.05, 0.05, 0.01).asDiagonal(), &uncertain_terms);
  EXPECT_LT(uncertain, 2.0) << uncertain_terms.dump();
  EXPECT_EQ(uncertain_terms["landmarks_in_range"].get<int>(), 4);
  EXPECT_GT(uncertain_terms["loc"].get<double>(), 0.9);
  // slam none (zero covariance): no localisation term at all, the same choice as well localised
  EXPECT_GT(chosen_goal_x(Eigen::Matrix3d::Zero()), 10.0);
}

// the goal a robot at (6.4, 3) chooses with `first` as its covariance and then, 20 s later, with
// `second`: the covariance feedback of the localisability term in two plans
std::pair<double, double> goals_as_the_covariance_changes(const Eigen::Matrix3d& first, const Eigen::Matrix3d& second,
                                                         double goal_hysteresis, nlohmann::json* second_terms) {
  const OccupancyGrid grid = two_frontier_grid();
  TrialConfig c;
  c.planner.name = "integrated";
  c.planner.settings<IntegratedConfig>().goal_hysteresis = goal_hysteresis;
  auto planner = make_planner(c);
  TeamEstimate est;
  est.poses = {{6.4, 3.0, 0.0}};
  est.landmarks = west_landmarks();
  std::vector<ControlOutput> control(1);
  Comms comms(CommsConfig{}, 1, Rng(1));
  std::vector<RobotDirective> directives(1);
  double goals[2] = {0.0, 0.0};
  for (int k = 0; k < 2; ++k) {
    est.pose_covariances = {k == 0 ? first : second};
    TeamView view;
    view.step = k == 0 ? 1 : 41;
    view.time = view.step * 0.5;  // past the replanning period
    view.config = &c;
    view.grid = &grid;
    view.estimate = &est;
    view.last_control = &control;
    std::vector<Event> events;
    planner->plan(view, comms, directives, events);
    bool planned = false;
    for (const Event& e : events)
      if (e.type == "PLAN") {
        const nlohmann::json data = nlohmann::json::parse(e.data_json);
        goals[k] = data["goal"][0].get<double>();
        if (k == 1 && second_terms) *second_terms = data["terms"];
        planned = true;
      }
    EXPECT_TRUE(planned) << "no plan " << k;
  }
  return {goals[0], goals[1]};
}

TEST(Integrated, WithAGoalHysteresisTheCovarianceFeedbackDoesNotSwapGoals) {
  const Eigen::Matrix3d uncertain = Eigen::Vector3d(0.05, 0.05, 0.01).asDiagonal();
  const Eigen::Matrix3d certain = Eigen::Vector3d(1e-8, 1e-8, 1e-8).asDiagonal();
  // the reference: uncertain it heads west to the landmarks, localised it turns east (the
  // Willow oscillation, docs/results.md, in two plans)
  nlohmann::json terms;
  const auto [west, east] = goals_as_the_covariance_changes(uncertain, certain, 0.0, &terms);
  ASSERT_LT(west, 2.0);
  ASSERT_GT(east, 10.0) << terms.dump();
  // a margin of 1 (the scores' terms lie in [0, 1] with weights 1, 0.5 and 1.5): the west goal,
  // still a target, stays, and the plan says what it was kept over
  const auto [first, kept] = goals_as_the_covariance_changes(uncertain, certain, 1.0, &terms);
  EXPECT_LT(first, 2.0);
  EXPECT_LT(kept, 2.0) << "the goal was swapped: " << terms.dump();
  ASSERT_TRUE(terms.contains("kept_over")) << terms.dump();
  EXPECT_GT(terms["kept_over"]["goal"][0].get<double>(), 10.0);
  // a margin smaller than what the east goal gains lets it win
  const auto [again_west, small_margin] = goals_as_the_covariance_changes(uncertain, certain, 1e-6, nullptr);
  EXPECT_LT(again_west, 2.0);
  EXPECT_GT(small_margin, 10.0);
}

TEST(Integrated, FinishesSmall) {
  for (const char* slam : {"none", "ekf"})
    for (int robots : {1, 3}) testing::expect_explores_small("integrated", robots, slam);
}

}  // namespace
}  // namespace explora

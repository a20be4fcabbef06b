// The hybrid strategy (reference 2.7): the safe zone and its gateways, the gateway chosen at a
// door, the return to precise poses above the high threshold and back to exploring below the
// low one, the thresholds raised after an excursion that taught the grid nothing, the frontiers
// and nodes not worth going to; whole trials.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>

#include <cmath>

#include "explora/config.h"
#include "explora/planner.h"
#include "explora/planners/hybrid.h"
#include "explora/robot.h"
#include "explora/trial.h"

#include "crafted_world.h"
#include "planners/safe_zone.h"

namespace explora {
namespace {

using testing::wall;
using testing::walled_grid;

// room A (x < 4 m) and room B joined by a 1 m door at y 1.5-2.5 m; unknown beyond x = 15 m
OccupancyGrid two_rooms() {
  OccupancyGrid grid = walled_grid(16, 4, 15.0);
  wall(grid, 3.95, 0.0, 4.05, 1.5);
  wall(grid, 3.95, 2.5, 4.05, 4.0);
  return grid;
}

struct HybridDrive {
  TrialConfig config;
  std::unique_ptr<Planner> planner;
  TeamEstimate estimate;
  Comms comms{CommsConfig{}, 1, Rng(1)};
  std::vector<RobotDirective> directives{1};
  std::vector<ControlOutput> control{1};
  std::vector<Event> events;
  int k = 0;

  explicit HybridDrive(Pose2 start, double threshold_growth = HybridConfig{}.threshold_growth,
                       void (*adjust)(HybridConfig&) = nullptr) {
    config.planner.name = "hybrid";
    config.planner.settings<HybridConfig>().threshold_growth = threshold_growth;
    if (adjust) adjust(config.planner.settings<HybridConfig>());
    planner = make_planner(config);
    estimate.poses = {start};
    estimate.pose_covariances = {Eigen::Matrix3d::Zero()};
  }
  void step(const OccupancyGrid& grid) {
    TeamView view;
    view.step = ++k;
    view.time = k * config.simulation.dt;
    view.config = &config;
    view.grid = &grid;
    view.estimate = &estimate;
    view.last_control = &control;
    comms.deliver(estimate.poses);
    events.clear();
    planner->plan(view, comms, directives, events);
    comms.take_sent();
    // the behaviours' command, or PLANNED's path through the path follower (as the trial does)
    const VelocityCommand v = directives[0].mode == RobotDirective::Mode::kFollowPath
                                  ? follow_path(grid, estimate.poses[0], directives[0].path, config.controller,
                                                config.robot.v_max, config.robot.w_max, config.robot.passage_radius())
                                        .command
                                  : directives[0].velocity;
    estimate.poses[0] = unicycle_step(estimate.poses[0], v.v, v.w, config.simulation.dt);
  }
  const Event* find(const std::string& type) const {
    for (const Event& e : events)
      if (e.type == type) return &e;
    return nullptr;
  }
};

TEST(SafeZone, StopsAtDilatedObstaclesNotAtUnknownCells) {
  OccupancyGrid grid = walled_grid(8, 8, 6.0);
  wall(grid, 3.0, 2.0, 3.05, 6.0);  // a wall 1 m east of the centre
  const GridGeometry& g = grid.geometry();
  SafeZone zone;
  zone.compute(grid, g.index(20, 40), 50, 2);
  EXPECT_TRUE(zone.contains(g.index(27, 40)));   // 3 cells before the wall
  EXPECT_FALSE(zone.contains(g.index(28, 40)));  // within the dilation
  EXPECT_FALSE(zone.contains(g.index(35, 40)));  // behind the wall
  EXPECT_TRUE(zone.contains(g.index(20, 5)));    // around it, within the radius
  SafeZone open;
  open.compute(grid, g.index(45, 10), 30, 0);
  EXPECT_TRUE(open.contains(g.index(70, 10)));  // unknown cells do not block
  EXPECT_FALSE(open.contains(g.index(76, 10)));  // beyond the radius
}

TEST(Hybrid, FindsTheGatewayAtADoor) {
  const OccupancyGrid grid = two_rooms();
  HybridDrive drive({1.5, 2.0, 0.0});
  drive.step(grid);
  const Event* plan = drive.find("PLAN");
  ASSERT_NE(plan, nullptr);
  EXPECT_EQ(nlohmann::json::parse(plan->data_json)["terms"]["type"], "gateway") << plan->data_json;
  const double gx = nlohmann::json::parse(plan->data_json)["goal"][0].get<double>(), gy = nlohmann::json::parse(plan->data_json)["goal"][1].get<double>();
  EXPECT_GT(gx, 4.0) << "the gateway opens room B, beyond the door";
  // the straight line to it crosses x = 4 m inside the door
  const double t = (4.0 - 1.5) / (gx - 1.5), y_at_door = 2.0 + t * (gy - 2.0);
  EXPECT_GT(y_at_door, 1.5);
  EXPECT_LT(y_at_door, 2.5);
  EXPECT_EQ(drive.directives[0].behaviour, "planned");
  // driving: it goes through the door into room B without touching a wall
  for (int i = 0; i < 200 && drive.estimate.poses[0].x < 5.0; ++i) {
    drive.step(grid);
    const Pose2& p = drive.estimate.poses[0];
    ASSERT_NE(grid.state(grid.geometry().index_at(p.x, p.y)), CellState::kOccupied);
  }
  EXPECT_GE(drive.estimate.poses[0].x, 5.0);
}

// marks the cells of [x0, x1) x [y0, y1) m free, as if the laser had just seen them
void learn_free(OccupancyGrid& grid, double x0, double y0, double x1, double y1) {
  const GridGeometry& g = grid.geometry();
  for (int y = g.world_to_cell_y(y0); y < g.world_to_cell_y(y1); ++y)
    for (int x = g.world_to_cell_x(x0); x < g.world_to_cell_x(x1); ++x) grid.set_state(g.index(x, y), CellState::kFree);
}

TEST(Hybrid, ReturnsToPrecisePosesAboveTheHighThresholdUntilBelowTheLow) {
  OccupancyGrid grid = walled_grid(12, 4, 10.0);
  HybridDrive drive({1.0, 2.0, 0.0});
  for (int i = 0; i < 40; ++i) drive.step(grid);  // well localised: precise poses along the way
  EXPECT_EQ(drive.directives[0].behaviour, "explore");
  const double x_before = drive.estimate.poses[0].x;
  ASSERT_GT(x_before, 3.0);
  // the excursion taught the grid 3 m^2 (more than excursion_min_gain): a return, not a raise
  learn_free(grid, 10.0, 0.5, 11.0, 3.5);
  // dispersion 9 pi sigma^2: 0.28 m^2 > 0.06
  drive.estimate.pose_covariances[0] = Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal();
  drive.step(grid);
  const Event* loc = drive.find("LOCALISATION");
  ASSERT_NE(loc, nullptr);
  EXPECT_TRUE(nlohmann::json::parse(loc->data_json)["badly_localised"].get<bool>());
  const Event* plan = drive.find("PLAN");
  ASSERT_NE(plan, nullptr);
  EXPECT_EQ(nlohmann::json::parse(plan->data_json)["terms"]["type"], "precise") << plan->data_json;
  EXPECT_LT(nlohmann::json::parse(plan->data_json)["goal"][0].get<double>(), x_before);
  EXPECT_EQ(drive.directives[0].behaviour, "act-loc");
  // between the thresholds (0.04 m^2): still returning, and it heads back west
  const double sigma2 = 0.04 / (9 * kPi);
  drive.estimate.pose_covariances[0] = Eigen::Vector3d(sigma2, sigma2, 0.001).asDiagonal();
  for (int i = 0; i < 30; ++i) {
    drive.step(grid);
    EXPECT_EQ(drive.find("LOCALISATION"), nullptr);
    EXPECT_NE(drive.directives[0].behaviour, "explore");
  }
  EXPECT_LT(drive.estimate.poses[0].x, x_before);
  // below the low threshold: exploring again, toward the frontier
  drive.estimate.pose_covariances[0] = Eigen::Vector3d(1e-5, 1e-5, 1e-5).asDiagonal();  // 0.0028 m^2
  drive.step(grid);
  loc = drive.find("LOCALISATION");
  ASSERT_NE(loc, nullptr);
  EXPECT_FALSE(nlohmann::json::parse(loc->data_json)["badly_localised"].get<bool>());
  plan = drive.find("PLAN");
  ASSERT_NE(plan, nullptr);
  EXPECT_NE(nlohmann::json::parse(plan->data_json)["terms"]["type"], "precise");
  EXPECT_NE(drive.directives[0].behaviour, "act-loc");
}

TEST(Hybrid, RaisesItsThresholdsInsteadOfReturningWhenTheExcursionTaughtTheGridNothing) {
  const OccupancyGrid grid = walled_grid(12, 4, 10.0);  // nothing new is ever seen
  for (const double growth : {2.0, 1.0}) {
    HybridDrive drive({1.0, 2.0, 0.0}, growth);
    for (int i = 0; i < 40; ++i) drive.step(grid);
    const double x_before = drive.estimate.poses[0].x;
    drive.estimate.pose_covariances[0] = Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal();  // 0.28 m^2
    drive.step(grid);
    if (growth == 1.0) {  // the reference: back to the precise poses
      ASSERT_NE(drive.find("LOCALISATION"), nullptr);
      EXPECT_EQ(drive.find("THRESHOLDS_RAISED"), nullptr);
      EXPECT_EQ(drive.directives[0].behaviour, "act-loc");
      continue;
    }
    EXPECT_EQ(drive.find("LOCALISATION"), nullptr);
    const Event* raised = drive.find("THRESHOLDS_RAISED");
    ASSERT_NE(raised, nullptr);
    const nlohmann::json data = nlohmann::json::parse(raised->data_json);
    EXPECT_DOUBLE_EQ(data["scale"].get<double>(), 8.0) << raised->data_json;  // 0.06 -> 0.48 m^2
    EXPECT_DOUBLE_EQ(data["threshold_high"].get<double>(), 0.48);
    EXPECT_DOUBLE_EQ(data["excursion_gain_m2"].get<double>(), 0.0);
    // it goes on exploring east, toward the frontier
    for (int i = 0; i < 20; ++i) {
      drive.step(grid);
      EXPECT_NE(drive.directives[0].behaviour, "act-loc");
    }
    EXPECT_GT(drive.estimate.poses[0].x, x_before);
  }
}

// a tree that sees nothing (safe zones of 1 m, no gateways) in a corridor whose frontier is 8 m away
void blind_tree(HybridConfig& hc) {
  hc.tree_radius = 1.0;
  hc.esz_radius = 1.0;
  hc.utility_radius = 1.0;
  hc.min_gateway_length = 100000;
}
void blind_tree_as_the_reference(HybridConfig& hc) {
  blind_tree(hc);
  hc.nearest_frontier_beyond_tree = false;
}

TEST(Hybrid, GoesToTheNearestFrontierBeyondATreeOfValueZero) {
  const OccupancyGrid grid = walled_grid(12, 4, 10.0);
  HybridDrive drive({2.0, 2.0, 0.0}, HybridConfig{}.threshold_growth, blind_tree);
  bool beyond = false;
  for (int i = 0; i < 200 && drive.estimate.poses[0].x < 8.5; ++i) {
    drive.step(grid);
    if (const Event* plan = drive.find("PLAN"))
      beyond = beyond || nlohmann::json::parse(plan->data_json)["terms"].value("type", "") == "nearest frontier beyond the tree";
    ASSERT_FALSE(drive.planner->finished()) << "step " << i;
  }
  EXPECT_TRUE(beyond);
  EXPECT_GE(drive.estimate.poses[0].x, 8.5) << "it drove to the frontier along its path";

  // the reference: three zero plans, and a robot alone ends the exploration
  HybridDrive reference({2.0, 2.0, 0.0}, HybridConfig{}.threshold_growth, blind_tree_as_the_reference);
  for (int i = 0; i < 200 && !reference.planner->finished(); ++i) reference.step(grid);
  EXPECT_TRUE(reference.planner->finished());
  EXPECT_LT(reference.estimate.poses[0].x, 8.5);
}

// a fully known room with one pocket of unknown cells in the middle of the floor, as the inside
// of clutter no laser sees into (the planner alone runs here, so the grid never learns it)
OccupancyGrid room_with_a_pocket() {
  OccupancyGrid grid = walled_grid(8, 4, 100.0);
  const GridGeometry& g = grid.geometry();
  for (int y = g.world_to_cell_y(1.9); y < g.world_to_cell_y(2.2); ++y)
    for (int x = g.world_to_cell_x(5.9); x < g.world_to_cell_x(6.2); ++x) grid.set_state(g.index(x, y), CellState::kUnknown);
  return grid;
}

// the pocket's 9 cells are less unknown area than min_leaf_unknown_area: 0 lets its leaf count
void pocket_counts(HybridConfig& hc) { hc.min_leaf_unknown_area = 0.0; }
void pocket_as_the_reference(HybridConfig& hc) {
  hc.min_leaf_unknown_area = 0.0;
  hc.passed_frontier_radius = 0.0;
}

TEST(Hybrid, ALeafThatSeesLessUnknownAreaThanTheMinimumHasNoValue) {
  const OccupancyGrid grid = room_with_a_pocket();
  auto root_value = [&](void (*adjust)(HybridConfig&)) {
    HybridDrive drive({1.5, 2.0, 0.0}, HybridConfig{}.threshold_growth, adjust);
    drive.step(grid);
    const Event* plan = drive.find("PLAN");
    EXPECT_NE(plan, nullptr);
    return plan ? nlohmann::json::parse(plan->data_json)["tree"]["root_value"].get<double>() : -1.0;
  };
  EXPECT_EQ(root_value(nullptr), 0.0);
  EXPECT_GT(root_value(pocket_counts), 0.0);
}

TEST(Hybrid, AFrontierSeenUpCloseThatStaysOneIsNoTargetAnyMore) {
  const OccupancyGrid grid = room_with_a_pocket();
  HybridDrive drive({1.5, 2.0, 0.0}, HybridConfig{}.threshold_growth, pocket_counts);
  double nearest = 1e9;
  bool stalled = false;
  for (int i = 0; i < 600 && !drive.planner->finished(); ++i) {
    drive.step(grid);
    nearest = std::min(nearest, std::hypot(drive.estimate.poses[0].x - 6.05, drive.estimate.poses[0].y - 2.05));
    stalled = stalled || drive.find("STALLED");
  }
  EXPECT_TRUE(drive.planner->finished()) << "the pocket stayed a target";
  EXPECT_LT(nearest, 1.2) << "it went to look at the pocket first";
  EXPECT_FALSE(stalled) << "it let the pocket go once seen, without stalling at it";

  // the reference chases the pocket's value until the robot stalls at it (each pocket in turn,
  // on a real floor full of clutter)
  HybridDrive reference({1.5, 2.0, 0.0}, HybridConfig{}.threshold_growth, pocket_as_the_reference);
  bool reference_stalled = false;
  for (int i = 0; i < 600 && !reference.planner->finished(); ++i) {
    reference.step(grid);
    reference_stalled = reference_stalled || reference.find("STALLED");
  }
  EXPECT_TRUE(reference_stalled);
}

// A corridor known for 25 m, the robot at x = 9 m: its tree's root children are the gateway 8 m
// east, toward the unknown, and one 8 m west at the corridor's closed end (value 0). The robot is
// held where it is until the stall watch drops the east gateway.
TEST(Hybrid, ANodeOfValueZeroIsNoGoalWhenTheValuableOnesWereGivenUp) {
  const OccupancyGrid grid = walled_grid(30, 4, 25.0);
  HybridDrive drive({9.0, 2.0, 0.0});
  auto next_plan = [&](bool held) -> nlohmann::json {
    for (int i = 0; i < 100; ++i) {
      const Pose2 before = drive.estimate.poses[0];
      drive.step(grid);
      if (held) drive.estimate.poses[0] = before;
      const Event* plan = drive.find("PLAN");
      if (plan && (!held || drive.find("STALLED"))) return nlohmann::json::parse(plan->data_json);
    }
    return {};
  };
  const nlohmann::json first = next_plan(false);
  ASSERT_FALSE(first.is_null());
  EXPECT_GT(first["goal"][0].get<double>(), 15.0) << first;
  const nlohmann::json children = first["tree"]["root_children"];
  EXPECT_TRUE(std::any_of(children.begin(), children.end(), [](const nlohmann::json& c) {
    return c["at"][0].get<double>() < 3.0 && c["value"].get<double>() == 0.0;
  })) << "a west gateway of value 0: " << children;
  const nlohmann::json after_stall = next_plan(true);
  ASSERT_FALSE(after_stall.is_null()) << "no stall";
  // not the west gateway: the nearest frontier along a path, east, beyond the tree's given-up node
  EXPECT_EQ(after_stall["terms"]["type"], "nearest frontier beyond the tree") << after_stall;
  EXPECT_GT(after_stall["goal"][0].get<double>(), 20.0) << after_stall;
}

TEST(Hybrid, FinishesSmall) {
  for (const char* slam : {"none", "ekf"})
    for (int robots : {1, 3}) testing::expect_explores_small("hybrid", robots, slam);
}

}  // namespace
}  // namespace explora

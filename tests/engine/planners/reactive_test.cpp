// The reactive behaviour-based strategy (reference 2.3): escape from a U-shaped trap through the
// planned path to the nearest frontier, the optional return to precise poses, and whole trials.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

#include "explora/planners/reactive.h"
#include "explora/config.h"
#include "explora/planner.h"
#include "explora/robot.h"
#include "explora/trial.h"

#include "crafted_world.h"

namespace explora {
namespace {

using testing::wall;
using testing::walled_grid;

struct ReactiveDrive {
  TrialConfig config;
  std::unique_ptr<Planner> planner;
  TeamEstimate estimate;
  Comms comms{CommsConfig{}, 1, Rng(1)};
  std::vector<RobotDirective> directives;
  std::vector<ControlOutput> control;
  std::vector<Event> events;

  ReactiveDrive(const TrialConfig& c, Pose2 start) : config(c), planner(make_planner(c)), directives(1), control(1) {
    estimate.poses = {start};
    estimate.pose_covariances = {Eigen::Matrix3d::Zero()};
  }
  // one step: plan on the grid (and avoid the walls of `control_grid`, where given), then move the
  // estimate exactly as commanded
  void step(const OccupancyGrid& grid, int k, const OccupancyGrid* control_grid = nullptr) {
    TeamView view;
    view.step = k;
    view.time = k * config.simulation.dt;
    view.config = &config;
    view.grid = &grid;
    view.control_grid = control_grid;
    view.estimate = &estimate;
    view.last_control = &control;
    comms.deliver(estimate.poses);
    planner->plan(view, comms, directives, events);
    comms.take_sent();
    // the behaviours' command, or an escape path through the path follower (as the trial does)
    ASSERT_NE(directives[0].mode, RobotDirective::Mode::kIdle);
    const VelocityCommand v = directives[0].mode == RobotDirective::Mode::kVelocity
                                  ? directives[0].velocity
                                  : follow_path(view.local_grid(), estimate.poses[0], directives[0].path, config.controller,
                                                config.robot.v_max, config.robot.w_max, config.robot.passage_radius())
                                        .command;
    estimate.poses[0] = unicycle_step(estimate.poses[0], v.v, v.w, config.simulation.dt);
  }
};

// a robot of config `c` in the U of `grid`: trapped by the potentials, out through its escape
void expect_escapes_the_u(const TrialConfig& c, const OccupancyGrid& grid) {
  ReactiveDrive drive(c, {4.8, 3.0, 0.0});
  const GridGeometry& g = grid.geometry();
  bool trapped_inside = false, escaped = false;
  for (int k = 1; k <= 600 && !escaped; ++k) {
    drive.step(grid, k);
    const Pose2& p = drive.estimate.poses[0];
    ASSERT_NE(grid.state(g.index_at(p.x, p.y)), CellState::kOccupied) << "step " << k;
    escaped = p.x > 6.5;
  }
  for (const Event& e : drive.events)
    if (e.type == "MODE" && nlohmann::json::parse(e.data_json)["to"] == "escape" && nlohmann::json::parse(e.data_json)["reason"] == "local minimum") {
      trapped_inside = true;
      break;
    }
  EXPECT_TRUE(trapped_inside) << "the potentials alone should have stalled inside the U";
  EXPECT_TRUE(escaped) << "robot at " << drive.estimate.poses[0].x << ", " << drive.estimate.poses[0].y;
  bool planned = false;
  for (const Event& e : drive.events) planned = planned || e.type == "PLAN";
  EXPECT_TRUE(planned);
  EXPECT_FALSE(drive.planner->finished());
}

TEST(Reactive, EscapesAUShapedTrapThroughItsPlanner) {
  // a U open to the west around the robot; the only frontier lies east, behind its closed end
  OccupancyGrid grid = walled_grid(10, 6, 9.0);
  wall(grid, 3.5, 1.95, 6.0, 2.05);  // south arm
  wall(grid, 3.5, 3.95, 6.0, 4.05);  // north arm
  wall(grid, 5.95, 1.95, 6.05, 4.05);  // closed end
  for (const bool follows_path : {true, false}) {
    SCOPED_TRACE(follows_path ? "escape with the path follower" : "escape with the behaviours (reference)");
    TrialConfig c;
    c.planner.name = "reactive";
    c.planner.settings<ReactiveConfig>().escape_follows_path = follows_path;
    expect_escapes_the_u(c, grid);
  }
}

TEST(Reactive, ReturnsToPrecisePosesOnlyWhenIntegrated) {
  OccupancyGrid grid = walled_grid(10, 4, 9.0);
  for (bool integrate : {false, true}) {
    TrialConfig c;
    c.planner.name = "reactive";
    c.planner.settings<ReactiveConfig>().integrate_slam = integrate;
    ReactiveDrive drive(c, {2.0, 2.0, 0.0});
    for (int k = 1; k <= 20; ++k) drive.step(grid, k);  // well localised: precise poses behind it
    drive.estimate.pose_covariances[0] = Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal();  // 0.28 m^2
    drive.step(grid, 21);
    EXPECT_EQ(drive.directives[0].behaviour, integrate ? "return" : "explore");
    if (integrate) {
      // it heads back west, toward where it was well localised
      const double heading = drive.estimate.poses[0].theta;
      for (int k = 22; k <= 40; ++k) drive.step(grid, k);
      EXPECT_LT(std::cos(drive.estimate.poses[0].theta), std::cos(heading));
      drive.estimate.pose_covariances[0] = Eigen::Matrix3d::Zero();
      drive.step(grid, 41);
      EXPECT_EQ(drive.directives[0].behaviour, "explore");
    }
  }
}

// GridConfig::control_grid: avoid-obstacles and the path follower read the grid the controller
// reads (with anchored submaps the plain one, whose walls agree with the robot's estimate), not
// the planner's. A wall across the way in the control grid only: driven by the planner's grid
// alone the robot crosses it on its way to the frontier; with the control grid it keeps off it.
TEST(Reactive, AvoidsTheWallsOfTheControlGrid) {
  const OccupancyGrid grid = walled_grid(10, 6, 9.0);
  OccupancyGrid control = grid;
  wall(control, 6.45, 0.0, 6.55, 6.0);
  const GridGeometry& g = grid.geometry();
  TrialConfig c;
  c.planner.name = "reactive";
  for (const bool with_control : {false, true}) {
    SCOPED_TRACE(with_control ? "with the control grid" : "the planner's grid alone");
    ReactiveDrive drive(c, {4.8, 3.0, 0.0});
    double farthest_x = 0;
    for (int k = 1; k <= 400; ++k) {
      drive.step(grid, k, with_control ? &control : nullptr);
      const Pose2& p = drive.estimate.poses[0];
      farthest_x = std::max(farthest_x, p.x);
      if (with_control) {
        ASSERT_NE(control.state(g.index_at(p.x, p.y)), CellState::kOccupied) << "step " << k;
      }
    }
    if (with_control) EXPECT_LT(farthest_x, 6.45);
    else EXPECT_GT(farthest_x, 7.0);
  }
}

TEST(Reactive, FinishesSmall) {
  for (const char* slam : {"none", "ekf"})
    for (int robots : {1, 3}) testing::expect_explores_small("reactive", robots, slam);
}

}  // namespace
}  // namespace explora

#include "explora/motion_guard.h"

#include <gtest/gtest.h>

#include <vector>

#include "explora/robot.h"
#include "hand_made_grid.h"

namespace explora {
namespace {

constexpr double kVMax = 0.35, kWMax = 0.25, kDt = 0.5;

OccupancyGrid free_grid(int width, int height) { return testing::hand_made_grid(width, height, CellState::kFree); }

void occupy(OccupancyGrid& grid, double x, double y) {
  grid.set_state(grid.geometry().index_at(x, y), CellState::kOccupied);
}

std::vector<Eigen::Vector2d> square() { return RobotConfig{}.footprint_points(); }

// the smallest clearance the command's motion reaches over the next step, as the guard samples it
double clearance_after(const OccupancyGrid& grid, const Pose2& pose, const VelocityCommand& c) {
  return std::min(footprint_clearance(grid, unicycle_step(pose, c.v, c.w, 0.5 * kDt), square(), 1.0),
                  footprint_clearance(grid, unicycle_step(pose, c.v, c.w, kDt), square(), 1.0));
}

TEST(SignedDistanceToPolygon, IsNegativeInsideAndTheEuclideanDistanceOutside) {
  const auto sq = square();  // 0.5 m square about the origin
  EXPECT_NEAR(signed_distance_to_polygon({0.0, 0.0}, sq), -0.25, 1e-12);
  EXPECT_NEAR(signed_distance_to_polygon({0.2, 0.0}, sq), -0.05, 1e-12);
  EXPECT_NEAR(signed_distance_to_polygon({0.5, 0.0}, sq), 0.25, 1e-12);
  EXPECT_NEAR(signed_distance_to_polygon({0.35, 0.35}, sq), std::hypot(0.1, 0.1), 1e-12);
}

TEST(FootprintGuard, PassesACommandThatKeepsClearOfEveryOccupiedCell) {
  OccupancyGrid grid = free_grid(40, 40);
  for (double x = 0.05; x < 4.0; x += 0.1) occupy(grid, x, 1.05);  // a wall 0.8 m to the right
  const Pose2 pose{2.0, 1.85, 0.0};
  const ControllerConfig config;
  const Eigen::Vector2d target(3.5, 1.85);
  const GuardedCommand out = guard_command(grid, pose, square(), {kVMax, 0.0}, &target, config, kVMax, kWMax, kDt);
  EXPECT_EQ(out.action, GuardAction::kPassed);
  EXPECT_DOUBLE_EQ(out.command.v, kVMax);
  EXPECT_DOUBLE_EQ(out.command.w, 0.0);
}

// The whole Willow floor's trap, cut down: the field steers a square robot past a speck of clutter
// at an angle that takes its front corner into the speck (here: straight ahead while the speck
// lies in front of the left corner). The guard drives at the carrot instead, keeping clear.
TEST(FootprintGuard, ACommandThatTakesACornerIntoASpeckIsReplacedByOneThatKeepsClear) {
  OccupancyGrid grid = free_grid(40, 40);
  occupy(grid, 2.45, 2.25);
  const Pose2 pose{2.0, 2.0, 0.0};
  const ControllerConfig config;
  const VelocityCommand ahead{kVMax, 0.0};
  ASSERT_LT(clearance_after(grid, pose, ahead), config.guard_margin) << "the unguarded command must reach the speck";
  const Eigen::Vector2d carrot(3.5, 1.6);  // on a path that passes the speck on the right
  const GuardedCommand out = guard_command(grid, pose, square(), ahead, &carrot, config, kVMax, kWMax, kDt);
  EXPECT_NE(out.action, GuardAction::kPassed);
  EXPECT_NE(out.action, GuardAction::kNoSafeMotion);
  EXPECT_GE(clearance_after(grid, pose, out.command), config.guard_margin - 1e-9);

  ControllerConfig reference = config;
  reference.footprint_guard = false;
  const GuardedCommand unguarded = guard_command(grid, pose, square(), ahead, &carrot, reference, kVMax, kWMax, kDt);
  EXPECT_EQ(unguarded.action, GuardAction::kPassed);
  EXPECT_DOUBLE_EQ(unguarded.command.v, kVMax);
}

TEST(FootprintGuard, ARobotAlreadyNearAWallMayDriveAlongItAndBacksOutOfATurnIntoIt) {
  OccupancyGrid grid = free_grid(40, 40);
  for (double x = 0.05; x < 4.0; x += 0.1) occupy(grid, x, 1.75);  // cell centres 0.27 m from the robot's
  const Pose2 pose{2.0, 2.02, 0.0};
  ASSERT_LT(footprint_clearance(grid, pose, square(), 1.0), ControllerConfig{}.guard_margin);
  const ControllerConfig config;
  const GuardedCommand along = guard_command(grid, pose, square(), {kVMax, 0.0}, nullptr, config, kVMax, kWMax, kDt);
  EXPECT_EQ(along.action, GuardAction::kPassed);
  const GuardedCommand back = guard_command(grid, pose, square(), {-0.1, 0.0}, nullptr, config, kVMax, kWMax, kDt);
  EXPECT_EQ(back.action, GuardAction::kPassed);
  // a turn swings a corner into the wall: without a target the guard backs out straight instead
  const GuardedCommand into = guard_command(grid, pose, square(), {0.05, -0.25}, nullptr, config, kVMax, kWMax, kDt);
  EXPECT_EQ(into.action, GuardAction::kReverse);
  EXPECT_NE(into.action, GuardAction::kPassed);
}

TEST(FootprintGuard, WhereTheBodyCannotTurnItBacksOutStraight) {
  // a corridor 0.6 m wide between its walls' cell centres: a 0.5 m square fits straight, but a
  // turn of 0.125 rad already takes a corner past a wall cell's centre
  OccupancyGrid grid = free_grid(60, 30);
  for (double x = 0.05; x < 6.0; x += 0.1) {
    occupy(grid, x, 1.15);
    occupy(grid, x, 1.75);
  }
  const Pose2 pose{3.0, 1.42, 0.0};
  const ControllerConfig config;
  const Eigen::Vector2d behind(1.0, 1.42);  // a carrot behind the robot: the unicycle law turns round
  const VelocityCommand turn_round = unicycle_law(pose, behind - pose.position(), config, kVMax, kWMax);
  const GuardedCommand out = guard_command(grid, pose, square(), turn_round, &behind, config, kVMax, kWMax, kDt);
  EXPECT_EQ(out.action, GuardAction::kReverse);
  EXPECT_LT(out.command.v, 0.0);
  EXPECT_DOUBLE_EQ(out.command.w, 0.0);
}

TEST(FootprintGuard, WhenNoMotionKeepsClearTheCommandGoesOnForTheBumper) {
  // a box of occupied cells on the footprint's edges: every motion and turn comes nearer
  OccupancyGrid grid = free_grid(40, 40);
  for (double t = 1.75; t < 2.3; t += 0.1) {
    occupy(grid, t, 1.75);
    occupy(grid, t, 2.25);
    occupy(grid, 1.75, t);
    occupy(grid, 2.25, t);
  }
  const Pose2 pose{2.0, 2.0, 0.0};
  const ControllerConfig config;
  const Eigen::Vector2d target(3.5, 3.0);
  const GuardedCommand out = guard_command(grid, pose, square(), {kVMax, 0.1}, &target, config, kVMax, kWMax, kDt);
  EXPECT_EQ(out.action, GuardAction::kNoSafeMotion);
  EXPECT_DOUBLE_EQ(out.command.v, kVMax);
  EXPECT_DOUBLE_EQ(out.command.w, 0.1);
}

TEST(ControllerConfig, RefusesANegativeGuardMargin) {
  ControllerConfig bad;
  bad.guard_margin = -0.01;
  Validator check;
  bad.validate(check);
  ASSERT_EQ(check.issues().size(), 1u);
}

}  // namespace
}  // namespace explora

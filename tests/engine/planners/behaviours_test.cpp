// The behaviour layer: separable Gaussian sums against a direct sum, min-max normalisation,
// steering and the local-minimum test.
#include "planners/behaviours.h"

#include <gtest/gtest.h>

#include <cmath>

#include "explora/planners/reactive.h"

namespace explora {
namespace {

GridGeometry geometry() {
  GridGeometry g;
  g.resolution = 0.1;
  g.width = 200;
  g.height = 200;
  return g;
}

TEST(BehaviourField, SeparableSumMatchesTheDirectSum) {
  const GridGeometry g = geometry();
  const Pose2 pose{10.03, 9.97, 0};
  std::vector<int> cells;
  for (int k = 0; k < 60; ++k) cells.push_back(g.index(60 + (k * 37) % 80, 50 + (k * 53) % 90));
  const double sigma_m = 0.6;
  BehaviourField f;
  f.reset(g, pose, 9);
  f.add_cells(cells, 2.0, sigma_m, true);

  // direct: -sum exp(-d^2 / 2 s^2), then min-max normalised, times the weight
  const int rx = g.world_to_cell_x(pose.x), ry = g.world_to_cell_y(pose.y);
  const double s = sigma_m / g.resolution;
  std::vector<double> direct(81);
  for (int j = 0; j < 9; ++j)
    for (int i = 0; i < 9; ++i) {
      double sum = 0;
      for (int c : cells) {
        const double dx = rx - 4 + i - g.cell_x(c), dy = ry - 4 + j - g.cell_y(c);
        sum += std::exp(-(dx * dx + dy * dy) / (2 * s * s));
      }
      direct[static_cast<std::size_t>(j * 9 + i)] = -sum;
    }
  const double lo = *std::min_element(direct.begin(), direct.end()), hi = *std::max_element(direct.begin(), direct.end());
  ASSERT_GT(hi - lo, 0.0);
  for (int j = 0; j < 9; ++j)
    for (int i = 0; i < 9; ++i)
      EXPECT_NEAR(f.potential(i, j), 2.0 * (direct[static_cast<std::size_t>(j * 9 + i)] - lo) / (hi - lo), 1e-9);
}

TEST(BehaviourField, AttractionAndRepulsionPointTheRightWay) {
  const GridGeometry g = geometry();
  const Pose2 pose{10.05, 10.05, 0};
  const int rx = g.world_to_cell_x(pose.x), ry = g.world_to_cell_y(pose.y);
  BehaviourField f;
  f.reset(g, pose, 9);
  f.add_cells({g.index(rx + 30, ry)}, 1.0, 2.0, true);  // a source 3 m east
  Steering s = f.steer(1.5);
  EXPECT_FALSE(s.local_minimum);
  EXPECT_GT(s.direction.x(), 2.0);
  EXPECT_NEAR(s.direction.y(), 0.0, 1e-9);

  f.reset(g, pose, 9);
  f.add_cells({g.index(rx, ry + 6)}, 1.0, 0.3, false);  // an obstacle 0.6 m north
  s = f.steer(1.5);
  EXPECT_LT(s.direction.y(), -2.0);

  // points: a goal north-west, a robot to avoid right beside it makes no difference far away
  f.reset(g, pose, 9);
  f.add_points({{5.0, 15.0}}, 1.0, 15.0, true);
  s = f.steer(1.5);
  EXPECT_LT(s.direction.x(), -1.0);
  EXPECT_GT(s.direction.y(), 1.0);
}

TEST(BehaviourField, ALocalMinimumIsDeclaredAtTheCentre) {
  const GridGeometry g = geometry();
  const Pose2 pose{10.05, 10.05, 0};
  BehaviourField f;
  f.reset(g, pose, 9);
  EXPECT_TRUE(f.steer(1.5).local_minimum);  // no behaviour at all
  const int rx = g.world_to_cell_x(pose.x), ry = g.world_to_cell_y(pose.y);
  f.add_cells({g.index(rx, ry)}, 2.0, 1.0, true);  // the only attraction is under the robot
  EXPECT_TRUE(f.steer(1.5).local_minimum);
  // equal obstacles east and west and an attraction between them: a trap
  f.reset(g, pose, 9);
  f.add_cells({g.index(rx - 6, ry), g.index(rx + 6, ry)}, 100.0, 0.15, false);
  f.add_cells({g.index(rx, ry)}, 2.0, 6.0, true);
  EXPECT_TRUE(f.steer(1.5).local_minimum);
  // a zero weight adds nothing
  f.reset(g, pose, 9);
  f.add_cells({g.index(rx + 20, ry)}, 0.0, 1.0, true);
  EXPECT_EQ(f.potential(0, 0), 0.0);
  EXPECT_EQ(f.potential(8, 4), 0.0);
}

TEST(CommandFor, StopsAndTurnsOnALocalMinimum) {
  const ControllerConfig cc;
  Steering s;
  s.local_minimum = true;
  const VelocityCommand c = command_for(s, {0, 0, 0}, {0, 1}, cc, 0.35, 0.25);
  EXPECT_EQ(c.v, 0.0);
  EXPECT_GT(c.w, 0.0);
  s.local_minimum = false;
  s.direction = {3, 0};
  EXPECT_DOUBLE_EQ(command_for(s, {0, 0, 0}, {0, 1}, cc, 0.35, 0.25).v, 0.35);
}

// A robot pressed still is stalled after one window; one that turns in place or drives on is not;
// one that circles on a spot 0.3 m wide (the reactive field's loop of issue 18's `rooms` trial:
// 10,000 s at one wall) is stalled after ten windows, however it turns.
TEST(StallWatch, APressedOrCirclingRobotIsStalledADrivingOrTurningOneIsNot) {
  constexpr double kWindow = 10.0, kDt = 0.5;
  const auto stalls_within = [&](double seconds, const auto& pose_at) {
    StallWatch watch;
    for (double t = 0.0; t <= seconds + 1e-9; t += kDt)
      if (watch.stalled(pose_at(t), t, kWindow)) return t;
    return -1.0;
  };
  EXPECT_DOUBLE_EQ(stalls_within(60.0, [](double) { return Pose2{1.0, 2.0, 0.3}; }), kWindow);
  // turning in place at 0.5 rad/s for 60 s is no stall
  EXPECT_LT(stalls_within(60.0, [](double t) { return Pose2{1.0, 2.0, 0.5 * t}; }), 0.0);
  EXPECT_LT(stalls_within(60.0, [](double t) { return Pose2{1.0 + 0.2 * t, 2.0, 0.0}; }), 0.0);
  // a loop of 0.15 m radius at 0.25 rad/s: turning, never 0.1 m and 0.2 rad from one pose for long
  const auto circling = [](double t) {
    return Pose2{1.0 + 0.15 * std::cos(0.25 * t), 2.0 + 0.15 * std::sin(0.25 * t), 0.25 * t + 1.5707963};
  };
  EXPECT_DOUBLE_EQ(stalls_within(200.0, circling), 10 * kWindow);
  // a stall window of 0 turns the watch off
  StallWatch off;
  for (double t = 0.0; t <= 60.0; t += kDt) EXPECT_FALSE(off.stalled(Pose2{1.0, 2.0, 0.0}, t, 0.0));
}

}  // namespace
}  // namespace explora

#include "explora/controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace explora {
namespace {

constexpr double kVMax = 0.35, kWMax = 0.25;

OccupancyGrid free_grid(int width, int height) {
  GridGeometry g;
  g.resolution = 0.1;
  g.width = width;
  g.height = height;
  OccupancyGrid grid(g, GridConfig{});
  for (int c = 0; c < g.size(); ++c) grid.set_state(c, CellState::kFree);
  return grid;
}

TEST(ControllerConfig, Validates) {
  Validator ok;
  ControllerConfig{}.validate(ok);
  EXPECT_TRUE(ok.ok());
  ControllerConfig bad;
  bad.window_cells = 8;
  bad.avoid_sigma = 0;
  bad.k_turn = -1;
  Validator check;
  bad.validate(check);
  EXPECT_EQ(check.issues().size(), 3u);
}

TEST(UnicycleLaw, SignsAndClamps) {
  const ControllerConfig config;
  const Pose2 pose{0, 0, 0};
  VelocityCommand ahead = unicycle_law(pose, {1, 0}, config, kVMax, kWMax);
  EXPECT_DOUBLE_EQ(ahead.w, 0.0);
  EXPECT_DOUBLE_EQ(ahead.v, kVMax);

  VelocityCommand left = unicycle_law(pose, {0, 1}, config, kVMax, kWMax);
  EXPECT_DOUBLE_EQ(left.w, kWMax);  // 0.9 * pi/2 clamped
  EXPECT_NEAR(left.v, kVMax / (6.0 * kPi / 2 + 1.0), 1e-12);
  EXPECT_DOUBLE_EQ(unicycle_law(pose, {0, -1}, config, kVMax, kWMax).w, -kWMax);

  VelocityCommand slight = unicycle_law(pose, {std::cos(0.1), std::sin(0.1)}, config, kVMax, kWMax);
  EXPECT_NEAR(slight.w, 0.09, 1e-12);
  EXPECT_NEAR(slight.v, kVMax / 1.6, 1e-12);

  // the angle is wrapped: heading almost -pi, target almost +pi is a 0.1 rad turn, not a circle
  VelocityCommand wrapped = unicycle_law({0, 0, -kPi + 0.05}, {std::cos(kPi - 0.05), std::sin(kPi - 0.05)}, config,
                                         kVMax, kWMax);
  EXPECT_NEAR(wrapped.w, -0.09, 1e-9);
  EXPECT_EQ(unicycle_law(pose, {0, 0}, config, kVMax, kWMax).v, 0.0);
}

TEST(SteerTo, OpenSpaceHeadsTowardTheGoal) {
  const OccupancyGrid grid = free_grid(40, 40);
  const ControllerConfig config;
  const Pose2 pose{2.05, 2.05, 0.0};
  ControlOutput ahead = steer_to(grid, pose, {3.5, 2.05}, config, kVMax, kWMax);
  EXPECT_FALSE(ahead.local_minimum);
  EXPECT_NEAR(ahead.command.w, 0.0, 1e-9);
  EXPECT_NEAR(ahead.command.v, kVMax, 1e-9);
  EXPECT_EQ(ahead.carrot, Eigen::Vector2d(3.5, 2.05));

  ControlOutput left = steer_to(grid, pose, {2.05, 3.5}, config, kVMax, kWMax);
  EXPECT_FALSE(left.local_minimum);
  EXPECT_DOUBLE_EQ(left.command.w, kWMax);
  ControlOutput right = steer_to(grid, pose, {2.5, 1.0}, config, kVMax, kWMax);
  EXPECT_LT(right.command.w, 0.0);
  // a far goal still gives a direction
  ControlOutput far = steer_to(grid, pose, {500.0, 2.05}, config, kVMax, kWMax);
  EXPECT_FALSE(far.local_minimum);
  EXPECT_NEAR(far.command.w, 0.0, 1e-9);
}

TEST(SteerTo, TurnsAwayFromAWall) {
  OccupancyGrid grid = free_grid(40, 40);
  const GridGeometry& g = grid.geometry();
  for (int x = 0; x < 40; ++x) grid.set_state(g.index(x, 22), CellState::kOccupied);  // 2 cells to the left
  const ControllerConfig config;
  const Pose2 pose{2.05, 2.05, 0.0};
  ControlOutput out = steer_to(grid, pose, {3.5, 2.05}, config, kVMax, kWMax);
  EXPECT_FALSE(out.local_minimum);
  EXPECT_LT(out.command.w, 0.0);
  EXPECT_GT(out.command.v, 0.0);
}

TEST(SteerTo, LocalMinimumStopsButTurnsTowardTheGoal) {
  const OccupancyGrid grid = free_grid(40, 40);
  const ControllerConfig config;
  // the goal is the robot's own cell: the minimum sits at the window centre
  ControlOutput out = steer_to(grid, {2.05, 2.05, 0.0}, {2.05, 2.09}, config, kVMax, kWMax);
  EXPECT_TRUE(out.local_minimum);
  EXPECT_EQ(out.command.v, 0.0);
  EXPECT_DOUBLE_EQ(out.command.w, kWMax);
}

TEST(ChooseCarrot, FarthestPathCellInSight) {
  OccupancyGrid grid = free_grid(30, 30);
  const GridGeometry& g = grid.geometry();
  // an L-shaped path: east along y = 15 to x = 10, then north along x = 10
  std::vector<int> path;
  for (int x = 5; x <= 10; ++x) path.push_back(g.index(x, 15));
  for (int y = 16; y <= 28; ++y) path.push_back(g.index(10, y));
  const ControllerConfig config;
  const Pose2 pose{0.55, 1.55, 0.0};

  // open space: 1.5 m along the path (x = 5..10 is 0.5 m, then 1 m north)
  const Eigen::Vector2d open = choose_carrot(grid, pose, path, config);
  EXPECT_NEAR((open - g.cell_center(10, 25)).norm(), 0.0, 0.11);

  // a block hides the northern leg: the carrot stays at the corner
  for (int y = 16; y <= 29; ++y)
    for (int x = 6; x <= 9; ++x) grid.set_state(g.index(x, y), CellState::kOccupied);
  const Eigen::Vector2d corner = choose_carrot(grid, pose, path, config);
  EXPECT_EQ(corner, g.cell_center(10, 15));

  // unknown cells do not block sight
  for (int y = 16; y <= 29; ++y)
    for (int x = 6; x <= 9; ++x) grid.set_state(g.index(x, y), CellState::kUnknown);
  EXPECT_EQ(choose_carrot(grid, pose, path, config), open);
}

// distance from an occupied cell's centre to the segment p-q, the nearest over all of them
double nearest_occupied_to_line(const OccupancyGrid& grid, const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
  const GridGeometry& g = grid.geometry();
  double best = 1e9;
  for (int c = 0; c < g.size(); ++c)
    if (grid.state(c) == CellState::kOccupied) best = std::min(best, point_segment_distance(g.cell_center(c), {p, q}));
  return best;
}

// A point robot's line of sight past a wall's end sends a footprint into the end; with the
// robot's passage radius as clearance the carrot stays on the path until the corner is cleared.
TEST(ChooseCarrot, KeepsTheClearanceFromAWallEnd) {
  OccupancyGrid grid = free_grid(40, 40);
  const GridGeometry& g = grid.geometry();
  for (int y = 0; y <= 20; ++y) grid.set_state(g.index(10, y), CellState::kOccupied);  // a wall ending at y = 20
  std::vector<int> path;  // north beside the wall, round its end, then south on the far side
  for (int y = 14; y <= 24; ++y) path.push_back(g.index(7, y));
  for (int x = 8; x <= 13; ++x) path.push_back(g.index(x, 24));
  for (int y = 23; y >= 10; --y) path.push_back(g.index(13, y));
  ControllerConfig config;
  config.carrot_distance = 2.0;
  const Pose2 pose{g.cell_center(7, 19).x(), g.cell_center(7, 19).y(), kPi / 2};
  const Eigen::Vector2d point_robot = choose_carrot(grid, pose, path, config);
  const Eigen::Vector2d footprint = choose_carrot(grid, pose, path, config, 0.3);
  // the point robot's line cuts the corner within 0.3 m of the wall's end; the other keeps off
  EXPECT_LT(nearest_occupied_to_line(grid, pose.position(), point_robot), 0.3);
  EXPECT_GE(nearest_occupied_to_line(grid, pose.position(), footprint), 0.3);
  EXPECT_NE(point_robot, footprint);
  // and it still looks ahead along the path, not just at the next cell
  EXPECT_GT((footprint - pose.position()).norm(), 0.4);

  // a robot already 0.2 m from a long wall may drive along it: nothing brings it nearer
  const Pose2 beside{g.cell_center(8, 5).x(), g.cell_center(8, 5).y(), kPi / 2};
  std::vector<int> along;
  for (int y = 5; y <= 30; ++y) along.push_back(g.index(8, y));
  const Eigen::Vector2d ahead = choose_carrot(grid, beside, along, config, 0.3);
  EXPECT_NEAR(ahead.y() - beside.y, 2.0, 0.11);
}

TEST(ChooseCarrot, ResumesFromTheNearestPathCell) {
  const OccupancyGrid grid = free_grid(60, 10);
  const GridGeometry& g = grid.geometry();
  std::vector<int> path;
  for (int x = 0; x < 60; ++x) path.push_back(g.index(x, 5));
  ControllerConfig config;
  config.carrot_distance = 0.5;
  // the robot has already driven to x = 20
  const Eigen::Vector2d carrot = choose_carrot(grid, {2.05, 0.55, 0.0}, path, config);
  EXPECT_NEAR(carrot.x(), g.cell_center(25, 5).x(), 0.11);
}

TEST(FollowPath, ReportsGoalReachedNearTheEnd) {
  const OccupancyGrid grid = free_grid(40, 40);
  const GridGeometry& g = grid.geometry();
  std::vector<int> path;
  for (int x = 5; x <= 30; ++x) path.push_back(g.index(x, 20));
  const ControllerConfig config;

  ControlOutput far = follow_path(grid, {0.55, 2.05, 0.0}, path, config, kVMax, kWMax);
  EXPECT_FALSE(far.goal_reached);
  EXPECT_GT(far.command.v, 0.0);
  EXPECT_NEAR(far.command.w, 0.0, 1e-9);

  ControlOutput near = follow_path(grid, {2.83, 2.05, 0.0}, path, config, kVMax, kWMax);  // 2.2 cells away
  EXPECT_TRUE(near.goal_reached);
  EXPECT_EQ(near.command.v, 0.0);
  EXPECT_EQ(near.command.w, 0.0);

  ControlOutput none = follow_path(grid, {1.0, 1.0, 0.0}, {}, config, kVMax, kWMax);
  EXPECT_TRUE(none.goal_reached);
  EXPECT_EQ(none.command.v, 0.0);
}

// The whole Willow floor, 3 robots, nearest frontier, seed 3, `--slam none` (2026-12-20): robot 1
// stood 1,700 s in open space facing its carrot, in a local minimum of the potentials, and every
// new goal it was given led the same way. This is its grid around it at step 560 (29 x 29 cells,
// north up, the robot in the middle cell) and its path, as recorded.
TEST(FollowPath, DrivesAtTheCarrotOutOfALocalMinimum) {
  const std::vector<std::string> rows = {
      ".............................",
      ".............................",
      ".............................",
      ".............................",
      ".............................",
      "............##.....#....#..##",
      "###.........##..#############",
      "#####.......##.##############",
      "??#####.....##.....##........",
      "????###......................",
      "?????##......................",
      "????###......................",
      "?????##......................",
      "?????##......................",
      "????###......................",
      "?????##......................",
      "????###................#.....",
      "????##.................##....",
      "????##.......................",
      "????##.......................",
      ".???##.......................",
      ".???##..................####.",
      "#???##..................#?##.",
      ".???##..........##.....##.##.",
      "..??##..........###.....#....",
      "##??##........#..............",
      "#.??##.......................",
      "..??##..................####.",
      ".#??##.................#.?##.",
  };
  const int side = static_cast<int>(rows.size()), mid = side / 2;
  OccupancyGrid grid = free_grid(side, side);
  const GridGeometry& g = grid.geometry();
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) {
      const char c = rows[static_cast<std::size_t>(side - 1 - j)][static_cast<std::size_t>(i)];
      grid.set_state(g.index(i, j), c == '#' ? CellState::kOccupied : c == '?' ? CellState::kUnknown : CellState::kFree);
    }
  std::vector<int> path;
  for (const auto& [dx, dy] : std::vector<std::pair<int, int>>{{0, 0}, {0, 1}, {-1, 2}, {-2, 3}, {-3, 4}, {-4, 5}, {-5, 6},
                                                               {-6, 7}, {-6, 8}, {-6, 9}, {-6, 10}, {-7, 11}, {-8, 11}, {-9, 12}})
    path.push_back(g.index(mid + dx, mid + dy));
  // 0.03 m west and 0.01 m north of the cell's centre
  const Eigen::Vector2d here = g.cell_center(mid, mid) + Eigen::Vector2d(-0.03, 0.01);
  ControllerConfig config;
  const Eigen::Vector2d carrot = choose_carrot(grid, {here.x(), here.y(), 0.0}, path, config);
  ASSERT_EQ(carrot, g.cell_center(mid - 8, mid + 11));  // as recorded
  const Eigen::Vector2d to_carrot = carrot - here;
  const Pose2 facing{here.x(), here.y(), std::atan2(to_carrot.y(), to_carrot.x())};

  config.pursue_carrot_at_minimum = false;  // the reference: stop, turn toward the carrot
  const ControlOutput stands = follow_path(grid, facing, path, config, kVMax, kWMax);
  ASSERT_TRUE(stands.local_minimum);
  EXPECT_EQ(stands.command.v, 0.0);
  EXPECT_NEAR(stands.command.w, 0.0, 1e-12);  // it already faces the carrot: nothing would ever change

  config.pursue_carrot_at_minimum = true;
  const ControlOutput drives = follow_path(grid, facing, path, config, kVMax, kWMax);
  EXPECT_TRUE(drives.local_minimum);
  EXPECT_NEAR(drives.command.v, kVMax, 1e-12);
  EXPECT_NEAR(drives.command.w, 0.0, 1e-12);
}

}  // namespace
}  // namespace explora

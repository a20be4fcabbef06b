#include <gtest/gtest.h>

#include <cmath>

#include "explora/error.h"
#include "explora/robot.h"
#include "explora/scenario.h"
#include "explora/stereo_camera.h"
#include "explora/world.h"

namespace explora {
namespace {

// an open 12 m x 10 m box with a landmark every metre along its walls, 1 m up
Scenario open_box() {
  Scenario s;
  s.name = "open";
  s.source_path = "open.yaml";
  s.bounds = {0.0, 0.0, 12.0, 10.0};
  s.walls = {{{0, 0}, {12, 0}}, {{12, 0}, {12, 10}}, {{12, 10}, {0, 10}}, {{0, 10}, {0, 0}}};
  int id = 0;
  for (int x = 1; x < 12; ++x) {
    s.landmarks.push_back({id++, {double(x), 0.0, 1.0}});
    s.landmarks.push_back({id++, {double(x), 10.0, 1.0}});
  }
  for (int y = 1; y < 10; ++y) {
    s.landmarks.push_back({id++, {0.0, double(y), 1.0}});
    s.landmarks.push_back({id++, {12.0, double(y), 1.0}});
  }
  return s;
}

TEST(Placement, FixedStartsAreTakenInOrder) {
  Scenario s = open_box();
  s.starts = {{1, 1, 0}, {2, 1, 0.5}, {3, 1, 1.0}};
  const World world(s, 0.1, 1.0);
  Rng rng(1);
  const auto poses = choose_start_poses(s, world, 2, RobotConfig{}, CameraConfig{}, rng);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0], s.starts[0]);
  EXPECT_EQ(poses[1], s.starts[1]);
}

TEST(Placement, TooFewFixedStartsIsAnInputError) {
  Scenario s = open_box();
  s.starts = {{1, 1, 0}, {2, 1, 0}};
  const World world(s, 0.1, 1.0);
  Rng rng(1);
  try {
    choose_start_poses(s, world, 3, RobotConfig{}, CameraConfig{}, rng);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "open.yaml");
    EXPECT_NE(std::string(e.what()).find("scenario 'open' has 2 start poses but the trial asks for 3 robots"),
              std::string::npos)
        << e.what();
  }
}

std::vector<Pose2> grouped(std::uint64_t seed, int robots) {
  static const Scenario s = [] {
    Scenario t = open_box();
    t.placement = GroupedPlacement{};
    return t;
  }();
  static const World world(s, 0.1, 1.0);
  Rng rng = Rng::stream(seed, StreamKind::kPlacement, 0);
  return choose_start_poses(s, world, robots, RobotConfig{}, CameraConfig{}, rng);
}

TEST(Placement, GroupedStartsAreSeparatedClearAndInSight) {
  Scenario s = open_box();
  s.placement = GroupedPlacement{};
  const World world(s, 0.1, 1.0);
  const RobotConfig robot;
  const CameraConfig camera;
  const GroupedPlacement& gp = *s.placement;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Rng rng = Rng::stream(seed, StreamKind::kPlacement, 0);
    const auto poses = choose_start_poses(s, world, 4, robot, camera, rng);
    ASSERT_EQ(poses.size(), 4u);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      EXPECT_FALSE(world.footprint_collides(poses[i], robot.footprint_points()));
      EXPECT_GE(world.clearance(poses[i].position()), gp.clearance);
      EXPECT_GE(count_visible_landmarks(world, poses[i], camera), gp.min_landmarks_seen);
      EXPECT_LE(std::abs(poses[i].theta), kPi);
      for (std::size_t j = 0; j < i; ++j)
        EXPECT_GE((poses[i].position() - poses[j].position()).norm(), gp.min_separation);
      if (i > 0) {
        EXPECT_LE((poses[i].position() - poses[0].position()).norm(), gp.max_distance + 1e-9);
        EXPECT_TRUE(world.line_of_sight(poses[0].position(), poses[i].position(), 0.0));
      }
    }
  }
}

TEST(Placement, GroupedStartsAreDeterministicPerSeed) {
  const auto a = grouped(7, 3), b = grouped(7, 3), c = grouped(8, 3);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(Placement, GroupedStartsStayOutOfClosedRooms) {
  // a sealed 3 m x 3 m room in the corner is free space no robot could leave
  Scenario s = open_box();
  s.walls.push_back({{8, 6}, {11, 6}});
  s.walls.push_back({{11, 6}, {11, 9}});
  s.walls.push_back({{11, 9}, {8, 9}});
  s.walls.push_back({{8, 9}, {8, 6}});
  s.placement = GroupedPlacement{};
  const World world(s, 0.1, 1.0);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Rng rng(seed);
    for (const Pose2& p : choose_start_poses(s, world, 2, RobotConfig{}, CameraConfig{}, rng))
      EXPECT_FALSE(p.x > 8 && p.x < 11 && p.y > 6 && p.y < 9) << seed;
  }
}

TEST(Placement, GroupedStartsStayOutOfRoomsWhoseDoorTheFootprintDoesNotPass) {
  // a 4 m x 5 m room in the corner, its door in the wall y = 5 at x 9.0..9.0+w: 0.45 m is less
  // than the default robot's 0.6 m (0.5 m footprint + 0.1 m passage clearance), 0.8 m is more
  const auto starts_in_room = [](double door) {
    Scenario s = open_box();
    s.walls.push_back({{8, 5}, {8, 10}});
    s.walls.push_back({{8, 5}, {9, 5}});
    s.walls.push_back({{9 + door, 5}, {12, 5}});
    s.placement = GroupedPlacement{};
    const World world(s, 0.1, 1.0);
    int in_room = 0;
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
      Rng rng(seed);
      for (const Pose2& p : choose_start_poses(s, world, 2, RobotConfig{}, CameraConfig{}, rng))
        in_room += p.x > 8 && p.y > 5;
    }
    return in_room;
  };
  EXPECT_EQ(starts_in_room(0.45), 0);
  EXPECT_GT(starts_in_room(0.8), 0);  // the room is a place to start once the robot can leave it
}

TEST(Placement, GroupedStartsWithoutLandmarksStillSucceed) {
  // no heading can satisfy min_landmarks_seen; the best spot found is kept instead of failing
  Scenario s = open_box();
  s.landmarks.clear();
  s.placement = GroupedPlacement{};
  const World world(s, 0.1, 1.0);
  Rng rng(5);
  const auto poses = choose_start_poses(s, world, 3, RobotConfig{}, CameraConfig{}, rng);
  ASSERT_EQ(poses.size(), 3u);
  for (std::size_t i = 1; i < poses.size(); ++i)
    EXPECT_GE((poses[i].position() - poses[0].position()).norm(), s.placement->min_separation);
}

TEST(Placement, ImpossiblePlacementIsAnInputError) {
  Scenario s = open_box();
  s.bounds = {0.0, 0.0, 0.7, 0.7};
  s.walls = {{{0, 0}, {0.7, 0}}, {{0.7, 0}, {0.7, 0.7}}, {{0.7, 0.7}, {0, 0.7}}, {{0, 0.7}, {0, 0}}};
  s.placement = GroupedPlacement{};
  const World world(s, 0.1, 1.0);
  Rng rng(3);
  try {
    choose_start_poses(s, world, 2, RobotConfig{}, CameraConfig{}, rng);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("placement failed"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace explora

// The bumper (bumper.h, controller.bump_backoff_*): a robot driven into a wall reverses after the
// blocked motion, so a square footprint pressed against a wall is not pinned there; one that
// cannot reverse either slides along the wall.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "explora/config.h"
#include "explora/planner.h"
#include "explora/scenario.h"
#include "explora/trial.h"
#include "explora/world.h"
#include "bumper.h"

namespace explora {
namespace {

// drives straight ahead, whatever it sees
class ForwardPlanner : public Planner {
 public:
  void plan(const TeamView&, Comms&, std::vector<RobotDirective>& directives, std::vector<Event>&) override {
    for (RobotDirective& d : directives) {
      d.mode = RobotDirective::Mode::kVelocity;
      d.velocity = {0.3, 0.0};
    }
  }
  bool finished() const override { return false; }
};

// a 0.5 m square robot at x = 5 facing a wall at x = 5.6: at 0.15 m a step it reaches x = 5.3
// (0.05 m from the wall) and its next step is blocked
constexpr const char* kWallAhead = R"(name: wall-ahead
bounds: [0, 0, 10, 10]
walls:
  - [0, 0, 10, 0]
  - [10, 0, 10, 10]
  - [10, 10, 0, 10]
  - [0, 10, 0, 0]
  - [5.6, 1, 5.6, 9]
robots:
  starts:
    - [5, 5, 0]
)";

// smallest x the robot reaches over 40 steps after its first bump
double smallest_x_after_bump(double backoff_time) {
  register_planner({"test-forward", "always straight ahead (test)",
                    [](const TrialConfig&) { return std::make_unique<ForwardPlanner>(); }});
  const Scenario scenario = parse_scenario(kWallAhead, "<wall-ahead>");
  TrialConfig c;
  c.planner.name = "test-forward";
  c.controller.bump_backoff_time = backoff_time;
  c.controller.footprint_guard = false;  // the guard would stop the robot short of the wall it sees
  c.controller.wedge_window = 0.0;  // the bumper alone: a robot pressed for 10 s would back out along its track
  c.recording.robot_steps = false;
  Trial trial(scenario, c);
  double smallest = 1e9;
  bool bumped = false;
  for (int k = 0; k < 40; ++k) {
    trial.step();
    bumped = bumped || trial.result().metrics.collisions > 0;
    if (bumped) smallest = std::min(smallest, trial.true_poses()[0].x);
  }
  EXPECT_TRUE(bumped);
  return smallest;
}

TEST(Bumper, ARobotDrivenIntoAWallBacksOff) {
  // 1 s at 0.1 m/s: 0.1 m back from where the bump left it (x = 5.3)
  EXPECT_LT(smallest_x_after_bump(1.0), 5.25);
}

TEST(Bumper, WithoutItTheRobotStaysPressedAgainstTheWall) {
  EXPECT_GE(smallest_x_after_bump(0.0), 5.29);
}

// the bumper's contact in the team's grid (grid.bumper_contacts): the wall cell just ahead of the
// blocked robot is occupied for good, once, with a CONTACT event
TEST(Bumper, AContactMarksTheWallCellAheadInTheGrid) {
  register_planner({"test-forward", "always straight ahead (test)",
                    [](const TrialConfig&) { return std::make_unique<ForwardPlanner>(); }});
  const Scenario scenario = parse_scenario(kWallAhead, "<wall-ahead>");
  for (const bool marks : {true, false}) {
    TrialConfig c;
    c.planner.name = "test-forward";
    c.grid.bumper_contacts = marks;
    c.controller.footprint_guard = false;
    c.recording.robot_steps = false;
    Trial trial(scenario, c);
    for (int k = 0; k < 20; ++k) trial.step();
    ASSERT_GT(trial.result().metrics.collisions, 0);
    const GridGeometry& g = trial.grid().geometry();
    int contacts = 0;
    for (int cell = 0; cell < g.size(); ++cell) contacts += trial.grid().is_contact(cell);
    if (!marks) {
      EXPECT_EQ(contacts, 0);
      continue;
    }
    // the robot's front edge met the wall at x = 5.6, level with its centre (y = 5)
    const int ahead = g.index_at(5.61, 5.0);
    EXPECT_TRUE(trial.grid().is_contact(ahead));
    EXPECT_EQ(trial.grid().state(ahead), CellState::kOccupied);
    EXPECT_GE(contacts, 1);
    EXPECT_LE(contacts, 2);  // the same place, bumped again and again
  }
}

// The footprint guard (motion_guard.h) in a whole trial: the same robot, driven at the same wall,
// which its laser shows in the grid long before it gets there, stops short of it and never
// touches it; without the guard it bumps again and again.
TEST(Bumper, TheFootprintGuardKeepsARobotDrivenAtAWallItSeesFromTouchingIt) {
  register_planner({"test-forward", "always straight ahead (test)",
                    [](const TrialConfig&) { return std::make_unique<ForwardPlanner>(); }});
  const Scenario scenario = parse_scenario(kWallAhead, "<wall-ahead>");
  for (const bool guard : {true, false}) {
    TrialConfig c;
    c.planner.name = "test-forward";
    c.controller.footprint_guard = guard;
    c.recording.robot_steps = false;
    Trial trial(scenario, c);
    double largest_x = 0.0;
    for (int k = 0; k < 60; ++k) {
      trial.step();
      largest_x = std::max(largest_x, trial.true_poses()[0].x);
    }
    if (guard) {
      EXPECT_EQ(trial.result().metrics.collisions, 0);
      EXPECT_GT(trial.result().metrics.guarded_commands, 0);
      EXPECT_GT(largest_x, 5.1);  // it does drive up to the wall (front edge within 0.25 m of it)
    } else {
      EXPECT_GT(trial.result().metrics.collisions, 5);
    }
  }
}

// The pose a robot was pinned in on `rooms` (finish matrix, integrated, pf, 1 robot, ended by
// the stuck detector): its bottom edge 0.3 mm above a wall beneath it, heading 0.01 rad, so
// reversing runs into the wall and turning either way sweeps a corner into it.
constexpr const char* kWallBeneath = R"(name: wall-beneath
bounds: [0, 0, 10, 10]
walls:
  - [0, 0, 10, 0]
  - [10, 0, 10, 10]
  - [10, 10, 0, 10]
  - [0, 10, 0, 0]
  - [1, 4.75, 9, 4.75]
robots:
  starts:
    - [5, 8, 0]
)";

// the wall-beneath world with the default robot, and the pinned pose
class WallBeneath : public ::testing::Test {
 protected:
  const Scenario scenario = parse_scenario(kWallBeneath, "<wall-beneath>");
  const TrialConfig c{};
  const World world{scenario, c.grid.resolution, c.grid.margin};
  const std::vector<Eigen::Vector2d> footprint = c.robot.footprint_points();
  const double dt = c.simulation.dt;
  const Pose2 pinned_pose{5, 5.0028, 0.01};
  Bumper bumper{c.controller.bump_backoff_time, c.controller.bump_backoff_speed, c.robot.w_max, dt};
};

TEST_F(WallBeneath, APoseFlushAlongAWallIsBlockedForwardTurningAndBack) {
  const Pose2 pose = pinned_pose;
  ASSERT_FALSE(world.footprint_collides(pose, footprint));
  bool blocked = false;
  // what the controller commanded the pinned robot: forward, turning left
  EXPECT_EQ(world.move_footprint(pose, 0.03, 0.25, dt, footprint, blocked).x, pose.x);
  EXPECT_TRUE(blocked);
  EXPECT_EQ(world.move_footprint(pose, 0.03, -0.25, dt, footprint, blocked).x, pose.x);
  EXPECT_TRUE(blocked);
  // the bumper's reverse runs into the wall too; only driving straight on is free
  EXPECT_EQ(world.move_footprint(pose, -c.controller.bump_backoff_speed, 0.0, dt, footprint, blocked).x, pose.x);
  EXPECT_TRUE(blocked);
  EXPECT_GT(world.move_footprint(pose, 0.03, 0.0, dt, footprint, blocked).x, pose.x);
  EXPECT_FALSE(blocked);
  // a free motion is taken whole
  const Pose2 free = world.move_footprint({5, 8, 0}, 0.2, 0.5, dt, footprint, blocked);
  EXPECT_FALSE(blocked);
  EXPECT_NEAR(free.theta, 0.25, 1e-12);
}

TEST_F(WallBeneath, ARobotPinnedAlongAWallSlidesInsteadOfBackingOff) {
  Pose2 pose = pinned_pose;
  // what the controller commanded the pinned robot, over and over
  const VelocityCommand planned{0.03, 0.25};
  const double x0 = pose.x;
  bool blocked = false;
  for (int k = 0; k < 40; ++k) {
    const VelocityCommand command = bumper.command(planned);
    pose = bumper.move(world, footprint, pose, command, blocked);
    ASSERT_FALSE(world.footprint_collides(pose, footprint)) << k;
  }
  // blocked forward and blocked back, the old bumper left it there until the stuck detector ended
  // the trial; sliding, it gets along the wall by more than the detector's 0.2 m
  EXPECT_TRUE(bumper.pinned());
  EXPECT_GT(pose.x - x0, 0.2);
  EXPECT_GT(pose.y, pinned_pose.y) << "and never into the wall";
}

TEST_F(WallBeneath, AMotionThatGoesThroughWholeEndsTheSlide) {
  Pose2 pose = pinned_pose;
  bool blocked = false;
  for (int k = 0; k < 20; ++k) pose = bumper.move(world, footprint, pose, bumper.command({0.03, 0.25}), blocked);
  ASSERT_TRUE(bumper.pinned());
  // driving straight on is free (the heading rises off the wall): the slide ends there
  const Pose2 before = pose;
  pose = bumper.move(world, footprint, pose, bumper.command({0.1, 0.0}), blocked);
  EXPECT_GT(pose.x, before.x);
  EXPECT_FALSE(bumper.pinned());
  EXPECT_FALSE(blocked);
}

// The whole Willow floor, 3 robots, nearest frontier, seed 2, `--slam none` (2026-12-20): robot 1
// stood 1,500 s wedged between specks of clutter (the map's walls within 0.75 m of it, copied
// here), facing its carrot. Forward and reverse were blocked, and so was the slide; the controller
// asked for the same motion every step. Turning right while reversing went through.
constexpr const char* kWedged = R"(name: wedged
bounds: [32, 10, 37, 15]
walls:
  - [34.70, 11.65, 34.75, 11.65]
  - [34.55, 11.70, 34.60, 11.70]
  - [34.50, 11.75, 34.55, 11.75]
  - [34.30, 11.80, 34.35, 11.80]
  - [34.65, 11.80, 34.75, 11.80]
  - [34.25, 11.85, 34.50, 11.85]
  - [34.65, 11.85, 34.75, 11.85]
  - [34.55, 11.90, 34.60, 11.90]
  - [34.55, 12.00, 34.80, 12.00]
  - [33.65, 12.70, 34.15, 12.70]
  - [34.40, 12.70, 34.50, 12.70]
  - [34.15, 12.75, 34.40, 12.75]
  - [34.50, 12.75, 34.60, 12.75]
  - [34.10, 12.80, 34.15, 12.80]
  - [34.60, 12.80, 34.80, 12.80]
  - [34.10, 12.85, 34.15, 12.85]
  - [34.60, 12.85, 34.75, 12.85]
  - [34.80, 12.85, 34.85, 12.85]
  - [34.50, 12.90, 34.75, 12.90]
  - [34.80, 12.90, 34.85, 12.90]
  - [34.45, 12.95, 34.50, 12.95]
  - [34.40, 13.00, 34.45, 13.00]
  - [34.55, 13.00, 34.60, 13.00]
  - [34.65, 13.05, 34.75, 13.05]
  - [34.70, 13.10, 34.75, 13.10]
  - [34.10, 12.80, 34.10, 12.85]
  - [34.15, 12.70, 34.15, 12.75]
  - [34.15, 12.80, 34.15, 12.85]
  - [34.25, 11.75, 34.25, 11.85]
  - [34.30, 11.75, 34.30, 11.80]
  - [34.35, 11.65, 34.35, 11.80]
  - [34.40, 12.70, 34.40, 12.75]
  - [34.40, 13.00, 34.40, 13.35]
  - [34.45, 12.95, 34.45, 13.00]
  - [34.50, 11.75, 34.50, 11.85]
  - [34.50, 12.70, 34.50, 12.75]
  - [34.50, 12.90, 34.50, 12.95]
  - [34.55, 11.70, 34.55, 11.75]
  - [34.55, 11.90, 34.55, 12.00]
  - [34.55, 13.00, 34.55, 13.30]
  - [34.60, 11.70, 34.60, 11.90]
  - [34.60, 12.75, 34.60, 12.80]
  - [34.60, 12.85, 34.60, 13.00]
  - [34.65, 11.80, 34.65, 11.85]
  - [34.65, 13.05, 34.65, 13.20]
  - [34.70, 11.60, 34.70, 11.65]
  - [34.70, 13.10, 34.70, 13.20]
  - [34.75, 11.60, 34.75, 11.65]
  - [34.75, 11.80, 34.75, 11.85]
  - [34.75, 12.85, 34.75, 12.90]
  - [34.75, 13.05, 34.75, 13.10]
  - [34.80, 11.10, 34.80, 12.00]
  - [34.80, 12.80, 34.80, 12.85]
  - [34.80, 12.90, 34.80, 13.80]
  - [34.85, 12.85, 34.85, 12.90]
robots:
  starts:
    - [34.71401116120528, 12.383646848985176, 0.7532670926459151]
)";

TEST(Bumper, AWedgedRobotEscapesWhenEveryCommandedMotionIsBlocked) {
  const Scenario scenario = parse_scenario(kWedged, "<wedged>");
  const TrialConfig c{};
  const World world{scenario, c.grid.resolution, c.grid.margin};
  const std::vector<Eigen::Vector2d> footprint = c.robot.footprint_points();
  const Pose2 start = scenario.starts.at(0);
  ASSERT_FALSE(world.footprint_collides(start, footprint));
  bool blocked = false;
  // what the controller commanded, over and over: blocked, as were the reverse and the slide
  const VelocityCommand planned{0.299, 0.025};
  world.move_footprint(start, planned.v, planned.w, c.simulation.dt, footprint, blocked);
  ASSERT_TRUE(blocked);
  world.move_footprint(start, -c.controller.bump_backoff_speed, 0.0, c.simulation.dt, footprint, blocked);
  ASSERT_TRUE(blocked);
  world.move_footprint(start, planned.v, 0.0, c.simulation.dt, footprint, blocked);
  ASSERT_TRUE(blocked);

  Bumper bumper{c.controller.bump_backoff_time, c.controller.bump_backoff_speed, c.robot.w_max, c.simulation.dt};
  Pose2 pose = start;
  double farthest = 0.0;
  for (int k = 0; k < 120; ++k) {
    pose = bumper.move(world, footprint, pose, bumper.command(planned), blocked);
    ASSERT_FALSE(world.footprint_collides(pose, footprint)) << k;
    farthest = std::max(farthest, std::hypot(pose.x - start.x, pose.y - start.y));
  }
  // out of the wedge and driving: farther than the stuck detector's 0.2 m
  EXPECT_GT(farthest, 0.2);
  EXPECT_FALSE(bumper.pinned());
}

}  // namespace
}  // namespace explora

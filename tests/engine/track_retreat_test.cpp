// Backing out of a wedge along the track (track_retreat.h, controller.wedge_window): the arcs of
// the track driven backwards return the robot to the poses it came by, a robot that moves or is
// seldom blocked is no wedge, and a trial's robot wedged in a gap too narrow to turn in leaves it.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "explora/config.h"
#include "explora/planner.h"
#include "explora/robot.h"
#include "explora/scenario.h"
#include "explora/trial.h"
#include "hand_made_grid.h"
#include "track_retreat.h"

namespace explora {
namespace {

constexpr double kDt = 0.5, kVMax = 0.35, kWMax = 0.25;

const std::vector<Eigen::Vector2d> kSquare = {{0.25, 0.25}, {-0.25, 0.25}, {-0.25, -0.25}, {0.25, -0.25}};

// drives `commands` from `start`, telling the retreat each pose (never blocked); returns the last pose
Pose2 drive(TrackRetreat& retreat, Pose2 pose, const std::vector<VelocityCommand>& commands, std::vector<Pose2>* track) {
  for (const VelocityCommand& c : commands) {
    pose = unicycle_step(pose, c.v, c.w, kDt);
    retreat.observe(pose, false);
    if (track) track->push_back(pose);
  }
  return pose;
}

// the robot stands blocked (it does not move) for `steps`
void stand_blocked(TrackRetreat& retreat, const Pose2& pose, int steps) {
  for (int k = 0; k < steps; ++k) retreat.observe(pose, true);
}

TEST(TrackRetreat, DrivesTheTrackBackToThePoseItCameBy) {
  ControllerConfig config;
  config.retreat_distance = 10.0;
  TrackRetreat retreat(config, kDt, kVMax, kWMax);
  const OccupancyGrid grid = testing::hand_made_grid(100, 100, CellState::kFree);
  std::vector<Pose2> track{{2.0, 2.0, 0.3}};
  retreat.observe(track[0], false);
  // arcs, a turn in place, a reverse: every kind of step the simulated motion takes
  std::vector<VelocityCommand> commands;
  for (int k = 0; k < 12; ++k) commands.push_back({0.3, 0.1});
  for (int k = 0; k < 3; ++k) commands.push_back({-0.1, 0.05});
  for (int k = 0; k < 4; ++k) commands.push_back({0.0, -0.25});
  const Pose2 wedge = drive(retreat, track[0], commands, &track);
  EXPECT_FALSE(retreat.wedged());
  stand_blocked(retreat, wedge, 20);
  ASSERT_TRUE(retreat.wedged());
  const double planned = retreat.start(grid, kSquare);
  ASSERT_GT(planned, 0.0);
  // on an empty grid the first pose beyond wedge_radius ends it
  Pose2 pose = wedge;
  int arcs = 0;
  while (retreat.active()) {
    const VelocityCommand c = retreat.command();
    EXPECT_LE(std::abs(c.v), kVMax + 1e-12);
    EXPECT_LE(std::abs(c.w), kWMax + 1e-12);
    pose = unicycle_step(pose, c.v, c.w, kDt);
    retreat.observe(pose, false);
    ++arcs;
  }
  // the turn (4 arcs) and the reverse (3 of 0.05 m, the third the first beyond 0.1 m) driven back
  EXPECT_EQ(arcs, 4 + 3);
  const Pose2& expected = track[track.size() - 1 - static_cast<std::size_t>(arcs)];
  EXPECT_NEAR(pose.x, expected.x, 1e-9);
  EXPECT_NEAR(pose.y, expected.y, 1e-9);
  EXPECT_NEAR(wrap_angle(pose.theta - expected.theta), 0.0, 1e-9);
  EXPECT_GT((pose.position() - wedge.position()).norm(), config.wedge_radius);
  EXPECT_NEAR(planned, 3 * 0.05, 1e-9);
  EXPECT_FALSE(retreat.wedged()) << "a retreat starts a new window";
}

TEST(TrackRetreat, GoesOnUntilTheGridLeavesRoomToTurn) {
  ControllerConfig config;
  TrackRetreat retreat(config, kDt, kVMax, kWMax);
  // a corridor of occupied cells 0.3 m each side of y = 5 from x = 5 to x = 8: no room to turn in
  // it (0.354 m of reach + 0.05 m + half a cell)
  OccupancyGrid grid = testing::hand_made_grid(100, 100, CellState::kFree);
  for (int x = 50; x < 80; ++x) {
    grid.set_state(grid.geometry().index(x, 46), CellState::kOccupied);
    grid.set_state(grid.geometry().index(x, 53), CellState::kOccupied);
  }
  std::vector<Pose2> track{{3.0, 4.95, 0.0}};
  retreat.observe(track[0], false);
  const Pose2 wedge = drive(retreat, track[0], std::vector<VelocityCommand>(24, {0.3, 0.0}), &track);  // to x = 6.6
  stand_blocked(retreat, wedge, 20);
  ASSERT_TRUE(retreat.wedged());
  const double planned = retreat.start(grid, kSquare);
  Pose2 pose = wedge;
  while (retreat.active()) {
    const VelocityCommand c = retreat.command();
    pose = unicycle_step(pose, c.v, c.w, kDt);
    retreat.observe(pose, false);
  }
  // the first pose of the track (0.15 m apart) with every occupied centre farther than 0.454 m:
  // from (5.05, 4.65) that takes x < 4.709, so the pose at x = 4.65
  EXPECT_NEAR(pose.x, 4.65, 1e-9);
  EXPECT_NEAR(pose.y, 4.95, 1e-12);
  EXPECT_NEAR(planned, wedge.x - pose.x, 1e-9);
}

TEST(TrackRetreat, AMovingOrSeldomBlockedRobotIsNoWedge) {
  ControllerConfig config;  // 20 steps of 0.5 s, 5 of them blocked, within 0.1 m
  TrackRetreat moving(config, kDt, kVMax, kWMax);
  Pose2 pose{1.0, 1.0, 0.0};
  for (int k = 0; k < 40; ++k) {
    pose = unicycle_step(pose, 0.05, 0.0, kDt);  // 0.025 m a step: 0.5 m in a window
    moving.observe(pose, true);
  }
  EXPECT_FALSE(moving.wedged());
  TrackRetreat seldom(config, kDt, kVMax, kWMax);
  for (int k = 0; k < 40; ++k) seldom.observe(pose, k % 5 == 0);  // 4 of each 20 steps
  EXPECT_FALSE(seldom.wedged());
  TrackRetreat often(config, kDt, kVMax, kWMax);
  for (int k = 0; k < 40; ++k) often.observe(pose, k % 4 == 0);  // 5 of each 20
  EXPECT_TRUE(often.wedged());
  config.wedge_window = 0.0;
  TrackRetreat off(config, kDt, kVMax, kWMax);
  for (int k = 0; k < 40; ++k) off.observe(pose, true);
  EXPECT_FALSE(off.wedged());
}

TEST(TrackRetreat, StopsAtAJumpOfTheEstimate) {
  ControllerConfig config;
  TrackRetreat retreat(config, kDt, kVMax, kWMax);
  const OccupancyGrid grid = testing::hand_made_grid(100, 100, CellState::kFree);
  Pose2 pose{2.0, 2.0, 0.0};
  retreat.observe(pose, false);
  pose = drive(retreat, pose, std::vector<VelocityCommand>(4, {0.3, 0.0}), nullptr);
  pose.y += 0.2;  // a correction: no arc of the robot's takes it there
  retreat.observe(pose, false);
  pose = drive(retreat, pose, std::vector<VelocityCommand>(2, {0.02, 0.0}), nullptr);
  stand_blocked(retreat, pose, 20);
  ASSERT_TRUE(retreat.wedged());
  EXPECT_NEAR(retreat.start(grid, kSquare), 2 * 0.02 * kDt, 1e-12) << "the two arcs after the jump only";
  int arcs = 0;
  while (retreat.active()) {
    retreat.command();
    retreat.observe(pose, false);
    ++arcs;
  }
  EXPECT_EQ(arcs, 2);
}

TEST(TrackRetreat, ABlockedArcEndsTheRetreat) {
  ControllerConfig config;
  config.retreat_distance = 10.0;
  TrackRetreat retreat(config, kDt, kVMax, kWMax);
  const OccupancyGrid grid = testing::hand_made_grid(100, 100, CellState::kFree);
  Pose2 pose{2.0, 2.0, 0.0};
  retreat.observe(pose, false);
  pose = drive(retreat, pose, std::vector<VelocityCommand>(10, {0.01, 0.0}), nullptr);
  stand_blocked(retreat, pose, 20);
  ASSERT_TRUE(retreat.wedged());
  ASSERT_GT(retreat.start(grid, kSquare), 0.0);
  retreat.command();
  retreat.observe(pose, true);  // a teammate behind
  EXPECT_FALSE(retreat.active());
  EXPECT_FALSE(retreat.wedged()) << "the track is gone with the arc: a new window begins";
}

}  // namespace
}  // namespace explora

namespace explora {
namespace {

// straight ahead for `enter_steps`, then forward slowly while turning right toward a goal on the
// left of the corridor, as the controller did in the Willow wedge
class EnterThenTurnPlanner : public Planner {
 public:
  explicit EnterThenTurnPlanner(int enter_steps) : enter_steps_(enter_steps) {}
  void plan(const TeamView& view, Comms&, std::vector<RobotDirective>& directives, std::vector<Event>&) override {
    for (RobotDirective& d : directives) {
      d.mode = RobotDirective::Mode::kVelocity;
      d.velocity = view.step <= enter_steps_ ? VelocityCommand{0.3, 0.0} : VelocityCommand{0.06, -0.25};
      d.has_goal = view.step > enter_steps_;
      d.goal = {6.0, 2.0};
    }
  }
  bool finished() const override { return false; }

 private:
  int enter_steps_;
};

constexpr const char* kNarrowGap = R"(name: narrow-gap
bounds: [0, 0, 12, 10]
walls:
  - [0, 0, 12, 0]
  - [12, 0, 12, 10]
  - [12, 10, 0, 10]
  - [0, 10, 0, 0]
  - [5, 4.65, 9, 4.65]
  - [5, 5.35, 9, 5.35]
  - [5, 0, 5, 4.65]
  - [5, 5.35, 5, 10]
robots:
  starts:
    - [3, 5, 0]
)";

struct GapOutcome {
  Pose2 pose;
  int collisions = 0;
  int retreats = 0;
};

// 300 s of the planner above in the 0.70 m gap, 20 steps (3 m) in: the robot's front is then 1.25
// m into the gap, where the 0.5 m square, 0.71 m across its diagonal, cannot turn
GapOutcome run_in_gap(double wedge_window) {
  register_planner({"test-enter-then-turn", "into a gap, then turn (test)",
                    [](const TrialConfig&) { return std::make_unique<EnterThenTurnPlanner>(20); }});
  const Scenario scenario = parse_scenario(kNarrowGap, "<narrow-gap>");
  TrialConfig c;
  c.planner.name = "test-enter-then-turn";
  c.controller.wedge_window = wedge_window;
  c.recording.robot_steps = false;
  Trial trial(scenario, c);
  for (int k = 0; k < 600; ++k) trial.step(nullptr);
  return {trial.true_poses()[0], trial.result().metrics.collisions, trial.result().metrics.retreats};
}

TEST(TrackRetreatTrial, AWedgedRobotBacksOutOfTheGapAndTurns) {
  // without it, the bumper's back-offs and escapes and the guard keep the robot rocking in place
  const GapOutcome off = run_in_gap(0.0);
  EXPECT_GT(off.pose.x, 5.5) << "the wedge this test is about did not happen";
  EXPECT_GT(off.collisions, 400);
  EXPECT_EQ(off.retreats, 0);
  const GapOutcome on = run_in_gap(ControllerConfig{}.wedge_window);
  EXPECT_GE(on.retreats, 1);
  EXPECT_LT(on.pose.x, 5.0) << "out of the gap";
  EXPECT_LT(on.pose.theta, -1.0) << "and turned toward its goal";
  EXPECT_LT(on.collisions, 100);
}

}  // namespace
}  // namespace explora

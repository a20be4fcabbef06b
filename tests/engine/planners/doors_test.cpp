// Doors (issue 18, item 3): two rooms of 6 x 5 m joined by one door in the wall x = 6, one robot
// in the first room, the true pose. Every strategy must explore the second room through a door
// wider than the footprint (0.5 m) plus the clearance (0.1 m), and end `done`; behind a narrower
// door the second room is not reachable (World::footprint_reachable), and every strategy must
// still end `done`, with the first room explored, instead of being caught at the door.
#include <gtest/gtest.h>

#include <string>

#include "explora/config.h"
#include "explora/scenario.h"
#include "explora/trial.h"
#include "every_strategy.h"

namespace explora {
namespace {

Scenario two_rooms_with_door(double width) {
  const double lo = 2.5 - width / 2, hi = 2.5 + width / 2;
  const std::string text =
      "name: door\n"
      "bounds: [0, 0, 12, 5]\n"
      "walls:\n"
      "  - [0, 0, 12, 0]\n"
      "  - [12, 0, 12, 5]\n"
      "  - [12, 5, 0, 5]\n"
      "  - [0, 5, 0, 0]\n"
      "  - [6, 0, 6, " + std::to_string(lo) + "]\n"
      "  - [6, " + std::to_string(hi) + ", 6, 5]\n"
      "landmarks:\n"
      "  generate: {spacing: 1.0, height: 1.0, jitter: 0.0, seed: 1, offset: 0.05}\n"
      "robots:\n"
      "  starts:\n"
      "    - [2, 2.5, 0]\n";
  return parse_scenario(text, "door.yaml");
}

// one robot of `strategy`, the true pose: `done`, with at least 97 % of what it can reach known
void expect_done_and_explored(const std::string& strategy, double width) {
  const Scenario scenario = two_rooms_with_door(width);
  TrialConfig c;
  c.planner.name = strategy;
  c.robots = 1;
  c.slam.backend = "none";
  apply_scenario_defaults(c, scenario);
  const TrialResult r = run_trial(scenario, c);
  EXPECT_EQ(r.termination, "done") << strategy << ", door " << width << " m: " << r.reason;
  EXPECT_GE(r.metrics.explored_fraction, 0.97) << strategy << ", door " << width << " m";
}

class DoorTest : public ::testing::TestWithParam<std::string> {};

TEST_P(DoorTest, EveryStrategyExploresTheRoomBehindADoorWiderThanTheFootprint) {
  // 0.65 m: 0.15 m wider than the footprint; 0.9 m is the door at which nearest frontier once
  // ended `done` at 90 %, its start room's frontier dropped with a goal reached at the start
  for (const double width : {0.65, 0.9, 1.2}) expect_done_and_explored(GetParam(), width);
}

TEST_P(DoorTest, EveryStrategyEndsDoneBeforeADoorNarrowerThanTheFootprintWithItsClearance) {
  // 0.55 m: the 0.5 m footprint fits, its clearance does not; 0.45 m: not even the footprint.
  // The goals at the door are given up, retried and abandoned (planner.no_progress_*)
  for (const double width : {0.45, 0.55}) expect_done_and_explored(GetParam(), width);
}

INSTANTIATE_TEST_SUITE_P(Strategies, DoorTest, testing::every_strategy(), testing::StrategyTestName());

// The grid's 10 cm cells show the 0.55 m door a little wider than it is, so the planner finds paths
// through it and the robot stalls there. With planner.close_stalled_passages the door is closed
// after three failures at it and the trial ends; without, the robot is sent at every frontier
// behind it in turn (33 failures, 1,305 s, before the footprint guard; with it the robot shuttles
// before the door and the trial ends `stuck`).
TEST(StalledPassages, ADoorTheFootprintDoesNotPassIsClosedAfterThreeFailuresThere) {
  const Scenario scenario = two_rooms_with_door(0.55);
  for (const bool close : {true, false}) {
    TrialConfig c;
    c.planner.name = "nearest-frontier";
    c.planner.close_stalled_passages = close;
    c.robots = 1;
    c.slam.backend = "none";
    apply_scenario_defaults(c, scenario);
    const TrialResult r = run_trial(scenario, c);
    if (close) {
      EXPECT_EQ(r.termination, "done") << r.reason;
      EXPECT_LT(r.metrics.exploration_time_s, 600.0);
    } else {
      // with the footprint guard the robot no longer bumps the jambs; shuttling before the door
      // it ends `stuck` (no robot moved 0.2 m in 300 s) after its first goals
      EXPECT_TRUE(r.termination != "done" || r.metrics.exploration_time_s > 900.0)
          << r.termination << " at " << r.metrics.exploration_time_s << " s";
    }
  }
}

}  // namespace
}  // namespace explora

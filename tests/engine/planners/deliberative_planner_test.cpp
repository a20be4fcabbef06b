// The deliberative strategies' no-progress rule (planner.no_progress_*, deliberative_planner.h): a
// goal that a robot makes no progress toward is given up, retried after a back-off that doubles,
// and abandoned for good only after its last try; a robot whose only targets are goals waiting
// for their retry waits instead of ending the team's exploration. A robot that can reach no
// frontier while a teammate explores: teammates_test.cpp, for every strategy. A passage closed
// after stalls is closed for good only where no robot needs it to get back to its start.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "crafted_world.h"

namespace explora {
namespace {

using testing::CraftedTeam;

struct Seen {
  double time;
  std::string type;
  double goal_x;  // NO_PROGRESS and PLAN
  int tries;      // NO_PROGRESS
  bool abandoned;
  bool awaits_retry;  // Planner::awaits_retry after the step
};

// one robot that never moves, in the corridor between frontiers A (x = 2 m) and B (x = 26 m)
std::vector<Seen> run_until_end(int tries, double limit_s) {
  TrialConfig c;
  c.planner.name = "nearest-frontier";
  c.planner.no_progress_tries = tries;
  CraftedTeam team(c, testing::crafted_corridor(false), {Pose2{5.0, 6.0, 0.0}});
  std::vector<Seen> seen;
  const double dt = c.simulation.dt;
  while (team.step_number * dt <= limit_s && !team.planner->finished()) {
    const double t = team.step_number * dt;
    const std::vector<Event> events = team.step();
    const bool awaits = team.planner->awaits_retry(t);
    for (const Event& e : events) {
      if (e.type != "NO_PROGRESS" && e.type != "PLAN" && e.type != "WAITING" && e.type != "END") continue;
      Seen s{t, e.type, 0.0, 0, false, awaits};
      const nlohmann::json data = nlohmann::json::parse(e.data_json);
      if (data.contains("goal")) s.goal_x = data["goal"][0].get<double>();
      if (data.contains("tries")) s.tries = data["tries"].get<int>();
      s.abandoned = data.value("abandoned", false);
      seen.push_back(s);
    }
  }
  return seen;
}

TEST(NoProgress, AGoalGivenUpIsRetriedAfterABackOffAndAbandonedAfterItsLastTry) {
  const std::vector<Seen> seen = run_until_end(3, 2000.0);
  ASSERT_FALSE(seen.empty());
  std::vector<Seen> failures;
  for (const Seen& s : seen)
    if (s.type == "NO_PROGRESS") failures.push_back(s);
  // three tries each of A and B, the last of each abandoning it
  ASSERT_EQ(failures.size(), 6u);
  int abandoned = 0, a_tries = 0;
  double last_a_failure = -1.0;
  for (const Seen& f : failures) {
    abandoned += f.abandoned;
    if (f.goal_x < 5.0) {
      ++a_tries;
      EXPECT_EQ(f.tries, a_tries);
      EXPECT_EQ(f.abandoned, a_tries == 3);
      // a retry comes no sooner than the back-off after the failure before (60 s, then 120 s),
      // and fails no sooner than no_progress_time (30 s) after that
      if (last_a_failure >= 0.0) {
        EXPECT_GE(f.time - last_a_failure, 60.0 * (a_tries == 2 ? 1 : 2) + 30.0 - 1e-9);
      }
      last_a_failure = f.time;
    }
  }
  EXPECT_EQ(abandoned, 2);
  EXPECT_EQ(a_tries, 3);
  // with both goals given up, the robot waited instead of ending the exploration...
  bool waited = false;
  for (const Seen& s : seen) {
    waited = waited || s.type == "WAITING";
    // a wait for a retry, which the trial's stuck detector does not count; planning is not one
    if (s.type == "WAITING" || s.type == "PLAN") {
      EXPECT_EQ(s.awaits_retry, s.type == "WAITING") << s.type << " at " << s.time << " s";
    }
  }
  EXPECT_TRUE(waited);
  // ...and it ends only after the last try of the last goal
  EXPECT_EQ(seen.back().type, "END");
  EXPECT_FALSE(seen.back().awaits_retry);
  EXPECT_GE(seen.back().time, failures.back().time);
}

// Three robots that never move, side by side, all sent to the nearer frontier, fail it in the same
// step: with two tries the second robot's failure abandons the goal, and the third robot's must not
// start its tries again (it did: the team then waited for retries of goals already abandoned, and
// on the whole Willow floor a team waiting so for 300 s was ended `stuck`).
TEST(NoProgress, AGoalAbandonedInAStepIsNotRetriedByTheOthersFailingItThen) {
  TrialConfig c;
  c.planner.name = "nearest-frontier";
  c.planner.no_progress_tries = 2;
  CraftedTeam team(c, testing::crafted_corridor(false), {Pose2{5.0, 6.0, 0.0}, Pose2{5.0, 5.5, 0.0}, Pose2{5.0, 6.5, 0.0}});
  int failures = 0, abandoned = 0, waits = 0;
  double end = -1.0;
  while (team.step_number * c.simulation.dt <= 400.0 && !team.planner->finished()) {
    const double t = team.step_number * c.simulation.dt;
    for (const Event& e : team.step()) {
      const nlohmann::json data = nlohmann::json::parse(e.data_json);
      if (e.type == "NO_PROGRESS") {
        ++failures;
        abandoned += data.value("abandoned", false);
      }
      waits += e.type == "WAITING";
      if (e.type == "END") end = t;
    }
  }
  // A at 30 s, B at 60 s, three failures each: the first a try, the next two abandoning
  EXPECT_EQ(failures, 6);
  EXPECT_EQ(abandoned, 4);
  EXPECT_EQ(waits, 0) << "nothing is left to wait for";
  EXPECT_GE(end, 60.0);
  EXPECT_LT(end, 61.0);
}

TEST(NoProgress, OneTryIsTheRuleOfBefore) {
  // the first failure abandons a goal; both gone, the robot ends the exploration at once
  const std::vector<Seen> seen = run_until_end(1, 2000.0);
  int failures = 0;
  bool waited = false;
  for (const Seen& s : seen) {
    failures += s.type == "NO_PROGRESS";
    waited = waited || s.type == "WAITING";
    if (s.type == "NO_PROGRESS") {
      EXPECT_TRUE(s.abandoned);
    }
  }
  EXPECT_EQ(failures, 2);
  EXPECT_FALSE(waited);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back().type, "END");
  EXPECT_LT(seen.back().time, 61.0 + 1e-9);
}

// The crafted corridor with the gap above (frontier C, x 14..16 m), its east end walled (no
// frontier B) and a wall across it at x = 20 m with a door 0.8 m wide: frontiers A and C lie west
// of the door. One robot that never moves of itself stands 0.5 m east of the door; it started at
// `start`. Once the door is closed for good the robot is put 2.5 m further east (as a robot backs
// off; standing at the door, its searches still enter the door's cramped edge cells, as a search
// may near its start). Returns the events of the stalls and reopenings up to the END.
std::vector<std::pair<std::string, nlohmann::json>> stalls_at_a_door(const Pose2& start) {
  TrialConfig c;
  c.planner.name = "nearest-frontier";
  OccupancyGrid grid = testing::crafted_corridor(true);
  const GridGeometry& g = grid.geometry();
  for (int y = 49; y <= 71; ++y) {
    grid.set_state(g.index(261, y), CellState::kOccupied);
    if (y < 56 || y > 63) grid.set_state(g.index(200, y), CellState::kOccupied);
  }
  CraftedTeam team(c, std::move(grid), {start});
  team.step();  // the start is the estimate of the first plan
  team.poses[0] = team.estimate.poses[0] = Pose2{20.55, 6.05, M_PI};
  std::vector<std::pair<std::string, nlohmann::json>> seen;
  while (team.step_number * c.simulation.dt <= 4000.0 && !team.planner->finished())
    for (const Event& e : team.step()) {
      if (e.type != "NO_PROGRESS" && e.type != "PASSAGES_REOPENED" && e.type != "END") continue;
      seen.emplace_back(e.type, nlohmann::json::parse(e.data_json));
      if (seen.back().second.value("passage_closed", false)) team.poses[0] = team.estimate.poses[0] = Pose2{23.05, 6.05, M_PI};
    }
  EXPECT_TRUE(team.planner->finished());
  return seen;
}

TEST(StalledPassages, ADoorClosedForGoodOnARobotsOnlyWayBackToItsStartIsReopened) {
  // started in the west, the robot came through the door: shut in by its closure, it reopens it
  std::vector<std::pair<std::string, nlohmann::json>> seen = stalls_at_a_door(Pose2{5.0, 6.0, 0.0});
  const auto closed = std::find_if(seen.begin(), seen.end(), [](const auto& e) { return e.second.value("passage_closed", false); });
  ASSERT_NE(closed, seen.end());
  EXPECT_NEAR(closed->second["stall"][0].get<double>(), 20.15, 0.11) << closed->second.dump();
  EXPECT_EQ(closed->second["stall_tries"].get<int>(), 3);
  ASSERT_NE(closed + 1, seen.end());
  EXPECT_EQ(closed[1].first, "PASSAGES_REOPENED");
  ASSERT_EQ(closed[1].second["places"].size(), 1u);
  EXPECT_EQ(closed[1].second["places"][0]["at"], closed->second["stall"]);
  EXPECT_EQ(seen.back().first, "END");
  EXPECT_EQ(seen.back().second["reason"], "no reachable frontier");
  EXPECT_EQ(seen.back().second["passages_closed"].get<int>(), 0);
  EXPECT_EQ(seen.back().second["passages_reopened"].get<int>(), 1);
  // from a start east of the door, the door is no way back: it stays closed, and the team ends
  seen = stalls_at_a_door(Pose2{25.0, 6.0, M_PI});
  for (const auto& e : seen) EXPECT_NE(e.first, "PASSAGES_REOPENED") << e.second.dump();
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back().first, "END");
  EXPECT_EQ(seen.back().second["reason"], "no reachable frontier");
  EXPECT_EQ(seen.back().second["passages_closed"].get<int>(), 1);
  EXPECT_EQ(seen.back().second["passages_reopened"].get<int>(), 0);
}

// With a control grid of its own beside anchored submaps (planner.seen_blocked_distance), a path
// the planner's grid shows open through what the control grid shows blocked just ahead is closed
// as a stall would be, before the robot gets there: here a wall across the corridor 1.2-1.5 m
// ahead of the robot, in the control grid only. The robot turns to the other frontier within a
// few steps, without a NO_PROGRESS; without a control grid, or with the rule off, it keeps going.
struct BlockedAhead {
  std::vector<nlohmann::json> blocked;  // PATH_BLOCKED data
  int failures = 0;                     // NO_PROGRESS
  double last_goal_x = -1.0;            // of the last PLAN
  double turned_at = -1.0;              // s, the first PLAN to frontier A (x = 2 m)
};
BlockedAhead plan_with_a_wall_ahead(bool control_grid, double seen_blocked_distance) {
  TrialConfig c;
  c.planner.name = "nearest-frontier";
  c.planner.seen_blocked_distance = seen_blocked_distance;
  CraftedTeam team(c, testing::crafted_corridor(false), {Pose2{20.0, 6.0, 0.0}});
  if (control_grid) {
    team.control_grid = team.grid;
    testing::wall(*team.control_grid, 21.2, 5.0, 21.5, 7.0);
  }
  BlockedAhead out;
  while (team.step_number * c.simulation.dt <= 20.0) {
    const double t = team.step_number * c.simulation.dt;
    for (const Event& e : team.step()) {
      const nlohmann::json data = nlohmann::json::parse(e.data_json);
      if (e.type == "PATH_BLOCKED") out.blocked.push_back(data);
      out.failures += e.type == "NO_PROGRESS";
      if (e.type == "PLAN") {
        out.last_goal_x = data["goal"][0].get<double>();
        if (out.last_goal_x < 5.0 && out.turned_at < 0.0) out.turned_at = t;
      }
    }
  }
  return out;
}

TEST(SeenBlocked, APathThroughWhatTheControlGridShowsBlockedClosesThePlaceBeforeTheRobotGetsThere) {
  const BlockedAhead seen = plan_with_a_wall_ahead(true, 2.0);
  ASSERT_FALSE(seen.blocked.empty());
  for (const nlohmann::json& b : seen.blocked) {
    // a cell of the wall, 1.2-1.5 m ahead, closed for the back-off
    EXPECT_GE(b["at"][0].get<double>(), 21.1) << b.dump();
    EXPECT_LE(b["at"][0].get<double>(), 21.6) << b.dump();
    EXPECT_GE(b["ahead_m"].get<double>(), 1.1) << b.dump();
    EXPECT_TRUE(b.contains("passage_closed_until_s")) << b.dump();
  }
  EXPECT_EQ(seen.failures, 0);
  EXPECT_GT(seen.turned_at, 0.0);
  EXPECT_LT(seen.turned_at, 5.0);
  EXPECT_LT(seen.last_goal_x, 5.0);
}

TEST(SeenBlocked, WithoutAControlGridOrWithTheRuleOffThePathStays) {
  for (const auto& [control_grid, distance] : {std::pair{false, 2.0}, std::pair{true, 0.0}}) {
    const BlockedAhead seen = plan_with_a_wall_ahead(control_grid, distance);
    EXPECT_TRUE(seen.blocked.empty()) << control_grid << " " << distance;
    EXPECT_GT(seen.last_goal_x, 25.0) << control_grid << " " << distance;
    EXPECT_LT(seen.turned_at, 0.0) << control_grid << " " << distance;
  }
}

}  // namespace
}  // namespace explora

// Whether closed cells cut a robot off from its start (planners/start_reachability.h).
#include "planners/start_reachability.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "explora/slam.h"
#include "explora/stalled_passages.h"
#include "../hand_made_grid.h"

namespace explora {
namespace {

// two rooms of 20 x 20 cells joined by a corridor 4 cells wide along rows 8-11, x 20 to 29
OccupancyGrid rooms_joined_by_a_corridor() {
  OccupancyGrid grid = testing::hand_made_grid(50, 20, CellState::kFree);
  const GridGeometry& g = grid.geometry();
  for (int x = 20; x < 30; ++x)
    for (int y = 0; y < 20; ++y)
      if (y < 8 || y > 11) grid.set_state(g.index(x, y), CellState::kOccupied);
  return grid;
}

// a closed disc of radius 2 cells around (cx, cy)
std::vector<std::uint8_t> disc(const GridGeometry& g, int cx, int cy) {
  std::vector<std::uint8_t> closed(static_cast<std::size_t>(g.size()), 0);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= 4) closed[static_cast<std::size_t>(g.index(x, y))] = 1;
  return closed;
}

struct Team {
  /// Robots at the cells of `starts`, in the two rooms.
  explicit Team(const std::vector<std::pair<int, int>>& starts) {
    estimate.poses.resize(starts.size());
    for (std::size_t r = 0; r < starts.size(); ++r) place(static_cast<int>(r), starts[r].first, starts[r].second);
  }
  /// The test of these starts, with no obstacle inflation and no clearance.
  StartReachability starts() const {
    PathCostConfig cost;
    cost.inflate_cells = 0;
    StartReachability s(0.15, 0.0, cost);
    s.remember_starts(view());
    return s;
  }
  OccupancyGrid grid = rooms_joined_by_a_corridor();
  TeamEstimate estimate;
  TeamView view() const {
    TeamView v;
    v.grid = &grid;
    v.estimate = &estimate;
    return v;
  }
  void place(int robot, int x, int y) {
    estimate.poses[static_cast<std::size_t>(robot)] = Pose2{grid.geometry().cell_center(x, y).x(), grid.geometry().cell_center(x, y).y(), 0.0};
  }
};

TEST(StartReachability, AClosureOnTheOnlyWayBackCutsTheRobotOffAndOneElsewhereDoesNot) {
  Team team({{5, 10}, {8, 5}});  // both start in the west room
  StartReachability starts = team.starts();
  const GridGeometry& g = team.grid.geometry();
  // robot 0 has gone through the corridor into the east room; robot 1 stayed home
  team.place(0, 40, 10);
  starts.remember_starts(team.view());  // the starts stay those of the first call
  EXPECT_TRUE(starts.cuts_off(team.view(), 0, disc(g, 25, 10)));   // across the corridor
  EXPECT_FALSE(starts.cuts_off(team.view(), 1, disc(g, 25, 10)));  // robot 1 stayed on its side
  EXPECT_FALSE(starts.cuts_off(team.view(), 0, disc(g, 45, 3)));   // a corner of the east room
  EXPECT_FALSE(starts.cuts_off(team.view(), 0, disc(g, 12, 15)));  // the west room, off the way home
  // back in the west room, the corridor's closure shuts it in no more
  team.place(0, 10, 10);
  EXPECT_FALSE(starts.cuts_off(team.view(), 0, disc(g, 25, 10)));
  // a robot standing in the closed cells is not shut in by them (CostMap::set_closed)
  team.place(0, 25, 10);
  EXPECT_FALSE(starts.cuts_off(team.view(), 0, disc(g, 25, 10)));
}

TEST(StartReachability, ARobotThatReachesNoStartEvenWithNothingClosedIsNotCutOffByAClosure) {
  Team team({{5, 10}});
  StartReachability starts = team.starts();
  const GridGeometry& g = team.grid.geometry();
  team.place(0, 40, 10);
  // the grid closes the corridor itself (a wall drawn at a drifted pose, say): no closure is to blame
  for (int y = 8; y <= 11; ++y) team.grid.set_state(g.index(22, y), CellState::kOccupied);
  EXPECT_FALSE(starts.cuts_off(team.view(), 0, disc(g, 25, 10)));
}

TEST(StartReachability, ATeamThatEndsWithARobotShutInByPassagesClosedForGoodSaysWhy) {
  Team team({{5, 10}, {8, 5}});  // both start in the west room
  StartReachability starts = team.starts();
  const GridGeometry& g = team.grid.geometry();
  // three failures in the corridor, westward from x = 27, close its middle for good
  StalledPassages stalls(0.3, 60.0, 3);
  std::vector<int> west;
  for (int x = 27; x >= 0; --x) west.push_back(g.index(x, 10));
  nlohmann::json data = nlohmann::json::object();
  for (double t : {0.0, 100.0, 400.0}) stalls.record(g, west, g.cell_center(27, 10), t, data);
  ASSERT_TRUE(data.value("passage_closed", false));
  // a frontier cell in the west room, which the corridor's closure hides from the east
  std::vector<std::uint8_t> frontier(static_cast<std::size_t>(g.size()), 0);
  frontier[static_cast<std::size_t>(g.index(2, 18))] = 1;
  EXPECT_EQ(starts.shut_in_reason(stalls, team.view(), frontier), "");  // both robots at home
  team.place(1, 40, 10);  // robot 1 in the east room
  EXPECT_EQ(starts.shut_in_reason(stalls, team.view(), frontier),
            "robot 1 is shut in: the 1 passages closed for good after stalls leave it no path back to its start, nor to "
            "the frontier it reaches without them");
  // shut in with no frontier it could reach anyway (none left; or one walled off), the team is done
  EXPECT_EQ(starts.shut_in_reason(stalls, team.view(), {}), "");
  std::vector<std::uint8_t> walled(static_cast<std::size_t>(g.size()), 0);
  walled[static_cast<std::size_t>(g.index(2, 18))] = 1;
  team.grid.set_state(g.index(2, 18), CellState::kOccupied);
  for (int x = 1; x <= 3; ++x)
    for (int y = 17; y <= 19; ++y)
      if (x != 2 || y != 18) team.grid.set_state(g.index(x, y), CellState::kOccupied);
  team.grid.set_state(g.index(2, 18), CellState::kFree);
  EXPECT_EQ(starts.shut_in_reason(stalls, team.view(), walled), "");
  // reopened, the corridor shuts no one in
  nlohmann::json reopened = nlohmann::json::array();
  EXPECT_EQ(stalls.reopen_cutting_off(g, 500.0, [&](const auto& closed) { return starts.cuts_off(team.view(), 1, closed); },
                                      reopened),
            1);
  EXPECT_EQ(starts.shut_in_reason(stalls, team.view(), frontier), "");
}

}  // namespace
}  // namespace explora

// The planner's grid beside anchored submaps (engine/src/planning_grid.h): the team's grid, with
// the cells a scan hit while the control grid showed them occupied, until the control grid
// clears them ("kept") or for the obstacle time ("recent").
#include "planning_grid.h"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "explora/occupancy_grid.h"

namespace explora {
namespace {

GridGeometry strip() {
  GridGeometry g;
  g.resolution = 0.1;
  g.width = 40;
  g.height = 10;
  return g;
}

// the team's grid (log-odds, the team's clamps) all free; the control grid (clamp 1.2) too
struct Grids {
  GridConfig team_config;
  OccupancyGrid team{strip(), team_config};
  OccupancyGrid control{strip(), team_config.control_grid_config()};
  Grids() {
    for (int c = 0; c < strip().size(); ++c) {
      team.set_state(c, CellState::kFree);
      control.set_state(c, CellState::kFree);
    }
    team.take_changed();
    control.take_changed();
  }
  // one scan hitting `cell` (as a robot's traced cells), applied to the control grid only: the
  // anchored vote of the team's grid keeps it free
  std::vector<std::vector<ScanCell>> hit(int cell, int times = 1) {
    for (int k = 0; k < times; ++k) control.apply({{cell, true}});
    return {{{cell, true}}};
  }
};

TEST(PlanningGrid, ACellTheControlGridSawOccupiedJustNowIsAnObstacleUntilTheObstacleTimePasses) {
  Grids g;
  PlanningGrid planning(g.team, 60.0);
  const int cell = strip().index(20, 5);
  EXPECT_EQ(planning.grid().state(cell), CellState::kFree);
  // a free cell of the clamp-1.2 grid needs two hits to read occupied: one is not an obstacle
  planning.update(g.team, g.control, g.hit(cell), g.control.take_changed(), 0.0);
  EXPECT_EQ(g.control.state(cell), CellState::kFree);
  EXPECT_EQ(planning.grid().state(cell), CellState::kFree);
  planning.update(g.team, g.control, g.hit(cell), g.control.take_changed(), 0.5);
  ASSERT_EQ(g.control.state(cell), CellState::kOccupied);
  EXPECT_EQ(planning.grid().state(cell), CellState::kOccupied);
  EXPECT_EQ(planning.overlaid_cells(), 1);
  EXPECT_EQ(g.team.state(cell), CellState::kFree);  // the team's grid is not touched
  // still an obstacle 59.5 s after the hit, with no scan hitting it since
  planning.update(g.team, g.control, {}, g.control.take_changed(), 60.0);
  EXPECT_EQ(planning.grid().state(cell), CellState::kOccupied);
  // and the team's value again once 60 s have passed
  planning.update(g.team, g.control, {}, g.control.take_changed(), 60.5);
  EXPECT_EQ(planning.grid().state(cell), CellState::kFree);
  EXPECT_EQ(planning.grid().percent(cell), g.team.percent(cell));
  EXPECT_EQ(planning.overlaid_cells(), 0);
}

TEST(PlanningGrid, AHitAgainKeepsTheObstacleAndMissesThatClearTheControlCellReleaseIt) {
  Grids g;
  PlanningGrid planning(g.team, 60.0);
  const int cell = strip().index(10, 3);
  planning.update(g.team, g.control, g.hit(cell, 2), g.control.take_changed(), 0.0);
  planning.update(g.team, g.control, g.hit(cell), g.control.take_changed(), 50.0);
  planning.update(g.team, g.control, {}, g.control.take_changed(), 100.0);
  EXPECT_EQ(planning.grid().state(cell), CellState::kOccupied);  // 50 s after its last hit
  // misses turn the control cell free (from the 1.2 clamp, at -0.4 a miss, the fourth): released at once
  std::vector<int> changed;
  for (int k = 0; k < 4; ++k) {
    g.control.apply({{cell, false}});
    for (int c : g.control.take_changed()) changed.push_back(c);
  }
  ASSERT_EQ(g.control.state(cell), CellState::kFree);
  planning.update(g.team, g.control, {}, changed, 100.5);
  EXPECT_EQ(planning.grid().state(cell), CellState::kFree);
  EXPECT_EQ(planning.overlaid_cells(), 0);
}

TEST(PlanningGrid, FollowsTheTeamGridExceptWhereItHoldsAnObstacle) {
  Grids g;
  PlanningGrid planning(g.team, 60.0);
  const int held = strip().index(5, 5), other = strip().index(30, 5);
  planning.update(g.team, g.control, g.hit(held, 2), g.control.take_changed(), 0.0);
  // the team's grid makes both cells unknown (a submap moved away) and a third occupied
  const int wall = strip().index(15, 2);
  g.team.assign({{held, 0.0f, false}, {other, 0.0f, false}, {wall, 4.0f, true}});
  g.team.mark_contact(strip().index(16, 2));
  planning.update(g.team, g.control, {}, g.control.take_changed(), 1.0);
  EXPECT_EQ(planning.grid().state(other), CellState::kUnknown);
  EXPECT_EQ(planning.grid().state(wall), CellState::kOccupied);
  EXPECT_TRUE(planning.grid().is_contact(strip().index(16, 2)));
  EXPECT_EQ(planning.grid().state(held), CellState::kOccupied);
  // released, the held cell takes what the team's grid says now
  planning.update(g.team, g.control, {}, g.control.take_changed(), 61.0);
  EXPECT_EQ(planning.grid().state(held), CellState::kUnknown);
  for (int c = 0; c < strip().size(); ++c) {
    EXPECT_EQ(planning.grid().state(c), g.team.state(c)) << c;
    EXPECT_EQ(planning.grid().percent(c), g.team.percent(c)) << c;
  }
}

TEST(PlanningGrid, KeptObstaclesLastUntilTheControlGridClearsThem) {
  Grids g;
  PlanningGrid planning(g.team, std::numeric_limits<double>::infinity());
  const int cell = strip().index(25, 4);
  planning.update(g.team, g.control, g.hit(cell, 2), g.control.take_changed(), 0.0);
  planning.update(g.team, g.control, {}, g.control.take_changed(), 5000.0);
  EXPECT_EQ(planning.grid().state(cell), CellState::kOccupied);
  std::vector<int> changed;
  for (int k = 0; k < 4; ++k) {
    g.control.apply({{cell, false}});
    for (int c : g.control.take_changed()) changed.push_back(c);
  }
  planning.update(g.team, g.control, {}, changed, 5000.5);
  EXPECT_EQ(planning.grid().state(cell), CellState::kFree);
  EXPECT_EQ(planning.overlaid_cells(), 0);
}

}  // namespace
}  // namespace explora

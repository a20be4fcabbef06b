#include "explora/clearance.h"

#include <gtest/gtest.h>

#include <cmath>

#include "explora/cost_map.h"
#include "explora/rng.h"
#include "hand_made_grid.h"

namespace explora {
namespace {

OccupancyGrid make_grid(int width, int height) { return testing::hand_made_grid(width, height, CellState::kFree); }

// a wall across the grid at column x = 10 with a gap of `gap` free cells starting at row 5
OccupancyGrid wall_with_gap(int gap) {
  OccupancyGrid grid = make_grid(21, 21);
  const GridGeometry& g = grid.geometry();
  for (int y = 0; y < 21; ++y)
    if (y < 5 || y >= 5 + gap) grid.set_state(g.index(10, y), CellState::kOccupied);
  return grid;
}

TEST(Clearance, CrampedCellsAreTheCentresNearerThanTheRadius) {
  OccupancyGrid grid = make_grid(15, 15);
  const GridGeometry& g = grid.geometry();
  grid.set_state(g.index(7, 7), CellState::kOccupied);
  std::vector<std::uint8_t> cramped;
  find_cramped_cells(grid, 0.3, cramped);
  for (int c = 0; c < g.size(); ++c) {
    const double d = std::hypot(g.cell_x(c) - 7, g.cell_y(c) - 7) * g.resolution;
    EXPECT_EQ(cramped[static_cast<std::size_t>(c)] != 0, d < 0.3 - 1e-9) << "cell " << g.cell_x(c) << "," << g.cell_y(c);
  }
  // exactly at the radius a cell is not cramped: (10, 7) is 0.3 m away
  EXPECT_EQ(cramped[static_cast<std::size_t>(g.index(10, 7))], 0);
  EXPECT_EQ(cramped[static_cast<std::size_t>(g.index(9, 8))], 1);
  find_cramped_cells(grid, 0.0, cramped);
  EXPECT_EQ(std::count(cramped.begin(), cramped.end(), 1), 0);
}

TEST(Clearance, TheWholeGridMaskAgreesWithTheOneCellTestOnRandomGrids) {
  Rng rng(11);
  for (const double radius : {0.05, 0.14, 0.3, 0.45}) {
    OccupancyGrid grid = make_grid(30, 20);
    const GridGeometry& g = grid.geometry();
    for (int c = 0; c < g.size(); ++c)
      if (rng.uniform() < 0.03) grid.set_state(c, CellState::kOccupied);
    std::vector<std::uint8_t> cramped;
    find_cramped_cells(grid, radius, cramped);
    for (int c = 0; c < g.size(); ++c) ASSERT_EQ(cramped[static_cast<std::size_t>(c)] != 0, is_cramped(grid, c, radius)) << radius;
  }
}

TEST(Clearance, APathDoesNotEnterAGapNarrowerThanTwoPassageRadii) {
  PathCostConfig config;
  // the gap's middle cell keeps 0.3 m to the wall cells' centres from 5 free cells on
  for (const auto& [gap, passes] : {std::pair{4, false}, std::pair{5, true}, std::pair{9, true}}) {
    const OccupancyGrid grid = wall_with_gap(gap);
    const GridGeometry& g = grid.geometry();
    CostMap with, without;
    with.set_clearance(0.3);
    // from 1 m before the wall: farther than twice the clearance, where the start's cells end
    with.compute(grid, g.index(0, 7), config);
    without.compute(grid, g.index(0, 7), config);
    // the far side of the wall, in the gap's rows
    EXPECT_TRUE(without.reachable(g.index(16, 7))) << gap;
    EXPECT_EQ(with.reachable(g.index(16, 7)), passes) << gap << " free cells";
  }
}

TEST(Clearance, APathLeavesATightPlaceButNeverGoesIntoOne) {
  const OccupancyGrid grid = wall_with_gap(4);
  const GridGeometry& g = grid.geometry();
  CostMap map;
  map.set_clearance(0.3);
  // a start in the gap: both sides are reachable through the cramped cells it stands in
  map.compute(grid, g.index(10, 6), PathCostConfig{});
  EXPECT_TRUE(map.reachable(g.index(3, 7)));
  EXPECT_TRUE(map.reachable(g.index(17, 7)));
  // a start 0.9 m from the wall, far from the gap: the cramped strip along the wall is out of reach
  map.compute(grid, g.index(1, 15), PathCostConfig{});
  EXPECT_TRUE(map.reachable(g.index(7, 15)));   // 0.3 m from the wall cells
  EXPECT_FALSE(map.reachable(g.index(8, 15)));  // 0.2 m
  EXPECT_FALSE(map.reachable(g.index(17, 7)));
}

TEST(Clearance, ARobotWithNoTargetOtherwiseIsPlannedOutOfItsPocket) {
  // a room closed by a gap of 4 free cells, too tight, and its only target beyond the gap
  const OccupancyGrid grid = wall_with_gap(4);
  const GridGeometry& g = grid.geometry();
  std::vector<std::uint8_t> target(static_cast<std::size_t>(g.size()), 0);
  target[static_cast<std::size_t>(g.index(17, 7))] = 1;
  CostMap map;
  map.set_clearance(0.3);
  // from 1 m before the wall: not even then
  map.compute(grid, g.index(0, 7), PathCostConfig{}, target, 1);
  EXPECT_TRUE(map.settled_targets().empty());
  // from a roomy cell 0.5 m before the gap (a pocket of a passage the grid has narrowed): within
  // twice the clearance of the start every free cell is open, so the search finds the target
  map.compute(grid, g.index(5, 7), PathCostConfig{}, target, 1);
  ASSERT_EQ(map.settled_targets().size(), 1u);
  EXPECT_TRUE(map.reachable(g.index(17, 7)));
  // with a target on its own side too, the tight passage stays closed
  target[static_cast<std::size_t>(g.index(2, 15))] = 1;
  map.compute(grid, g.index(5, 7), PathCostConfig{}, target, 0);
  EXPECT_EQ(map.settled_targets(), std::vector<int>{g.index(2, 15)});
}

TEST(Clearance, AGoalBesideAWallMovesToTheNearestCellThatIsNotCramped) {
  const OccupancyGrid grid = wall_with_gap(0);
  const GridGeometry& g = grid.geometry();
  FrontierCluster beside, open, no_room;
  beside.representative = g.index(9, 10);  // 0.1 m from the wall: moves to (7, 10), 0.3 m from it
  open.representative = g.index(3, 10);    // not cramped: stays
  no_room.representative = g.index(9, 4);  // shift limit 1 cell: nothing within it
  std::vector<FrontierCluster> clusters{beside, open};
  move_goals_out_of_cramped(grid, 0.3, 4.0, clusters);
  EXPECT_EQ(clusters[0].representative, g.index(7, 10));
  EXPECT_EQ(clusters[1].representative, g.index(3, 10));
  std::vector<FrontierCluster> near_limit{no_room};
  move_goals_out_of_cramped(grid, 0.3, 1.0, near_limit);
  EXPECT_EQ(near_limit[0].representative, g.index(9, 4));
  // no clearance, no move
  std::vector<FrontierCluster> off{beside};
  move_goals_out_of_cramped(grid, 0.0, 4.0, off);
  EXPECT_EQ(off[0].representative, g.index(9, 10));
}

TEST(Clearance, AGoalMovesOnlyThroughFreeCells) {
  // the goal sits in a pocket closed by occupied cells; the open side beyond the pocket's wall is
  // nearer than any free cell of the pocket that is not cramped, but not reachable through free cells
  OccupancyGrid grid = make_grid(21, 21);
  const GridGeometry& g = grid.geometry();
  for (int y = 0; y < 21; ++y) grid.set_state(g.index(10, y), CellState::kOccupied);
  for (int y = 0; y < 21; ++y) grid.set_state(g.index(12, y), CellState::kOccupied);
  FrontierCluster in_slot;
  in_slot.representative = g.index(11, 10);  // a one-cell slot between two walls
  std::vector<FrontierCluster> clusters{in_slot};
  move_goals_out_of_cramped(grid, 0.3, 4.0, clusters);
  EXPECT_EQ(clusters[0].representative, g.index(11, 10));
}

}  // namespace
}  // namespace explora

// The visible-region utility: ray casting over the estimated grid, stopped by occupied cells and
// not by unknown ones.
#include "planners/visible_utility.h"

#include <gtest/gtest.h>

#include <cmath>

namespace explora {
namespace {

// cells whose centre lies within r of the centre cell's centre
int disc_cells(int r) {
  int n = 0;
  for (int y = -r; y <= r; ++y)
    for (int x = -r; x <= r; ++x) n += x * x + y * y <= r * r;
  return n;
}

TEST(VisibleRegion, SeesTheWholeDiscThroughUnknownSpace) {
  OccupancyGrid grid(GridGeometry{0, 0, 0.1, 101, 101}, GridConfig{});
  VisibleRegion region;
  const int center = grid.geometry().index(50, 50);
  for (int r : {5, 20, 40}) {
    const int seen = region.count_unknown(grid, center, r);
    // every cell is unknown, so only the rays' coverage of the disc can lose cells
    EXPECT_LE(seen, disc_cells(r));
    EXPECT_GE(seen, 0.97 * disc_cells(r)) << "radius " << r;
  }
  // U normalises by pi r^2
  EXPECT_NEAR(visible_unknown_utility(region, grid, center, 4.0), 1.0, 0.03);
}

TEST(VisibleRegion, OccupiedCellsStopRaysUnknownOnesDoNot) {
  OccupancyGrid grid(GridGeometry{0, 0, 0.1, 121, 101}, GridConfig{});
  const GridGeometry& g = grid.geometry();
  // a closed square ring of walls at Chebyshev distance 10 around the centre
  for (int i = -10; i <= 10; ++i) {
    grid.set_state(g.index(50 + i, 40), CellState::kOccupied);
    grid.set_state(g.index(50 + i, 60), CellState::kOccupied);
    grid.set_state(g.index(40, 50 + i), CellState::kOccupied);
    grid.set_state(g.index(60, 50 + i), CellState::kOccupied);
  }
  VisibleRegion region;
  // inside the ring: the 19 x 19 unknown cells, nothing beyond it however large the radius
  EXPECT_EQ(region.count_unknown(grid, g.index(50, 50), 40), 19 * 19);
  // free cells do not count, and do not stop rays either
  for (int y = 45; y <= 55; ++y)
    for (int x = 45; x <= 55; ++x) grid.set_state(g.index(x, y), CellState::kFree);
  EXPECT_EQ(region.count_unknown(grid, g.index(50, 50), 40), 19 * 19 - 11 * 11);
  // from outside the ring its inside is hidden: the disc around (80, 50) of radius 25 reaches
  // into the ring (x > 55), yet none of the ring's cells may be counted
  int hidden = 0;
  for (int y = 40; y <= 60; ++y)
    for (int x = 40; x <= 60; ++x) hidden += (x - 80) * (x - 80) + (y - 50) * (y - 50) <= 25 * 25;
  ASSERT_GT(hidden, 20);
  const int outside = region.count_unknown(grid, g.index(80, 50), 25);
  EXPECT_LE(outside, disc_cells(25) - hidden);
  EXPECT_GE(outside, 0.95 * (disc_cells(25) - hidden));
}

}  // namespace
}  // namespace explora

#include "explora/frontier.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace explora {
namespace {

OccupancyGrid make_grid(int width, int height) {
  GridGeometry g;
  g.resolution = 0.1;
  g.width = width;
  g.height = height;
  return OccupancyGrid(g, GridConfig{});
}

void fill(OccupancyGrid& grid, int x0, int y0, int x1, int y1, CellState state) {
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) grid.set_state(grid.geometry().index(x, y), state);
}

TEST(Frontier, FreeRegionNextToUnknownRegion) {
  OccupancyGrid grid = make_grid(10, 6);
  fill(grid, 0, 0, 4, 5, CellState::kFree);  // x >= 5 stays unknown
  std::vector<int> expected;
  for (int y = 0; y < 6; ++y) expected.push_back(grid.geometry().index(4, y));
  EXPECT_EQ(find_frontier_cells(grid), expected);
}

TEST(Frontier, OccupiedNeighbourDisqualifies) {
  OccupancyGrid grid = make_grid(10, 6);
  fill(grid, 0, 0, 4, 5, CellState::kFree);
  grid.set_state(grid.geometry().index(5, 2), CellState::kOccupied);
  std::vector<int> expected;
  for (int y : {0, 4, 5}) expected.push_back(grid.geometry().index(4, y));
  EXPECT_EQ(find_frontier_cells(grid), expected);
}

TEST(Frontier, OutsideTheGridIsNeitherUnknownNorOccupied) {
  OccupancyGrid grid = make_grid(6, 6);
  fill(grid, 0, 0, 5, 5, CellState::kFree);
  EXPECT_TRUE(find_frontier_cells(grid).empty());
  grid.set_state(grid.geometry().index(5, 5), CellState::kUnknown);
  const std::vector<int> expected = {grid.geometry().index(4, 4), grid.geometry().index(5, 4),
                                     grid.geometry().index(4, 5)};
  EXPECT_EQ(find_frontier_cells(grid), expected);
}

TEST(Frontier, NoFreeCellNoFrontier) {
  const OccupancyGrid grid = make_grid(8, 8);
  EXPECT_TRUE(find_frontier_cells(grid).empty());
  EXPECT_TRUE(cluster_frontiers(grid, {}, 1).empty());
}

TEST(Frontier, MatchesTheDefinitionOnAPatternedGrid) {
  OccupancyGrid grid = make_grid(23, 17);
  const GridGeometry& g = grid.geometry();
  for (int c = 0; c < g.size(); ++c) {
    const int v = (c * 2654435761u >> 7) % 10;  // fixed pseudo-random pattern, mostly free
    grid.set_state(c, v < 6 ? CellState::kFree : v < 9 ? CellState::kUnknown : CellState::kOccupied);
  }
  std::vector<int> expected;
  for (int c = 0; c < g.size(); ++c) {
    if (grid.state(c) != CellState::kFree) continue;
    bool unknown = false, occupied = false;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = g.cell_x(c) + dx, y = g.cell_y(c) + dy;
        if (!g.in_bounds(x, y)) continue;
        unknown |= grid.state(g.index(x, y)) == CellState::kUnknown;
        occupied |= grid.state(g.index(x, y)) == CellState::kOccupied;
      }
    if (unknown && !occupied) expected.push_back(c);
  }
  EXPECT_FALSE(expected.empty());
  EXPECT_EQ(find_frontier_cells(grid), expected);
}

TEST(FrontierClusters, LineClusterMinSizeAndMiddle) {
  const OccupancyGrid grid = make_grid(10, 10);
  const GridGeometry& g = grid.geometry();
  std::vector<int> line;
  for (int y = 0; y < 7; ++y) line.push_back(g.index(4, y));
  const auto clusters = cluster_frontiers(grid, line, 6);
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].cells, line);
  EXPECT_EQ(clusters[0].representative, g.index(4, 3));
  EXPECT_TRUE(cluster_frontiers(grid, line, 8).empty());
  EXPECT_EQ(cluster_frontiers(grid, line, 7).size(), 1u);
}

TEST(FrontierClusters, RepresentativeIsTheMiddleOfTheDepthFirstOrder) {
  const OccupancyGrid grid = make_grid(10, 10);
  const GridGeometry& g = grid.geometry();
  // a T: row y = 0, x = 0..4, and a stem x = 2, y = 1..3
  std::vector<int> cells;
  for (int x = 0; x < 5; ++x) cells.push_back(g.index(x, 0));
  for (int y = 1; y < 4; ++y) cells.push_back(g.index(2, y));
  std::sort(cells.begin(), cells.end());
  const auto clusters = cluster_frontiers(grid, cells, 1);
  ASSERT_EQ(clusters.size(), 1u);
  // depth first along the row before the stem (neighbours in increasing index offset)
  const std::vector<int> order = {g.index(0, 0), g.index(1, 0), g.index(2, 0), g.index(3, 0),
                                  g.index(4, 0), g.index(2, 1), g.index(2, 2), g.index(2, 3)};
  EXPECT_EQ(clusters[0].cells, order);
  EXPECT_EQ(clusters[0].representative, g.index(4, 0));
}

TEST(FrontierClusters, SeparatedFrontiersGiveOrderedClusters) {
  OccupancyGrid grid = make_grid(20, 12);
  const GridGeometry& g = grid.geometry();
  // two unknown pockets in a free room, plus an unknown corner cell whose 3-cell frontier is too small
  fill(grid, 0, 0, 19, 11, CellState::kFree);
  fill(grid, 2, 7, 5, 11, CellState::kUnknown);
  fill(grid, 12, 0, 19, 2, CellState::kUnknown);
  grid.set_state(g.index(19, 11), CellState::kUnknown);
  const std::vector<int> cells = find_frontier_cells(grid);
  auto clusters = cluster_frontiers(grid, cells, 6);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_LT(*std::min_element(clusters[0].cells.begin(), clusters[0].cells.end()),
            *std::min_element(clusters[1].cells.begin(), clusters[1].cells.end()));
  // the first cluster hugs the lower-right pocket, the second the upper-left one
  for (int c : clusters[0].cells) EXPECT_GE(g.cell_x(c), 11);
  for (int c : clusters[1].cells) EXPECT_LE(g.cell_x(c), 6);
  std::size_t total = clusters[0].cells.size() + clusters[1].cells.size();
  EXPECT_EQ(total + 3, cells.size());
  for (const auto& cluster : clusters) {
    EXPECT_EQ(cluster.representative, cluster.cells[cluster.cells.size() / 2]);
  }
  // the input order does not matter
  std::vector<int> reversed(cells.rbegin(), cells.rend());
  const auto again = cluster_frontiers(grid, reversed, 6);
  ASSERT_EQ(again.size(), 2u);
  EXPECT_EQ(again[0].cells, clusters[0].cells);
  EXPECT_EQ(again[1].cells, clusters[1].cells);
}

TEST(FrontierClusters, SmallClusterIsDropped) {
  const OccupancyGrid grid = make_grid(10, 10);
  const GridGeometry& g = grid.geometry();
  const std::vector<int> cells = {g.index(1, 1), g.index(2, 2), g.index(7, 7)};
  const auto clusters = cluster_frontiers(grid, cells, 2);
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].cells, (std::vector<int>{g.index(1, 1), g.index(2, 2)}));
  EXPECT_EQ(clusters[0].representative, g.index(2, 2));
}

}  // namespace
}  // namespace explora

namespace explora {
namespace {

TEST(FrontierBlacklist, TakesOutOnlyTheCellsNearAPlaceNotTheirCluster) {
  const OccupancyGrid grid = make_grid(30, 10);
  const GridGeometry& g = grid.geometry();
  std::vector<int> line;  // one frontier line y = 5, x = 0..20; its goal cell is (10, 5)
  for (int x = 0; x <= 20; ++x) line.push_back(g.index(x, 5));
  ASSERT_EQ(cluster_frontiers(grid, line, 3).front().representative, g.index(10, 5));
  FrontierBlacklist blacklist;
  EXPECT_TRUE(blacklist.empty());
  blacklist.add(g, g.index(10, 5), 2.0);
  EXPECT_EQ(blacklist.places(), 1);
  EXPECT_TRUE(blacklist.contains(g.index(12, 5)));
  EXPECT_TRUE(blacklist.contains(g.index(11, 6)));   // sqrt 2 <= 2
  EXPECT_FALSE(blacklist.contains(g.index(12, 6)));  // sqrt 5 > 2
  EXPECT_FALSE(blacklist.contains(g.index(13, 5)));
  std::vector<int> left = line;
  blacklist.remove_from(left);
  ASSERT_EQ(left.size(), 16u);  // x = 8..12 gone
  // the rest of the line stays two targets of its own
  const auto clusters = cluster_frontiers(grid, left, 3);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].representative, g.index(4, 5));
  EXPECT_EQ(clusters[1].representative, g.index(17, 5));  // x = 13..20, its middle
  // a place at the grid's corner is clipped, not out of range
  blacklist.add(g, g.index(0, 0), 3.0);
  EXPECT_TRUE(blacklist.contains(g.index(0, 3)));
  EXPECT_EQ(blacklist.places(), 2);
}

TEST(Frontier, StoredStatesGiveTheSameCellsAsTheGrid) {
  GridGeometry g;
  g.width = 5;
  g.height = 1;
  const auto F = static_cast<std::uint8_t>(CellState::kFree), U = static_cast<std::uint8_t>(CellState::kUnknown),
             O = static_cast<std::uint8_t>(CellState::kOccupied);
  EXPECT_EQ(find_frontier_cells(g, {F, F, U, F, O}), (std::vector<int>{1}));
}

}  // namespace
}  // namespace explora

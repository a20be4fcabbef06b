#include "explora/cost_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <stdexcept>

#include "hand_made_grid.h"

namespace explora {
namespace {

OccupancyGrid make_grid(int width, int height, CellState fill_state) {
  return testing::hand_made_grid(width, height, fill_state);
}

PathCostConfig plain() {
  PathCostConfig config;
  config.proximity_weight = 0;
  config.inflated_cost = 0;
  config.inflate_cells = 1;
  return config;
}

TEST(PathCostConfig, Validates) {
  Validator ok;
  PathCostConfig{}.validate(ok);
  EXPECT_TRUE(ok.ok());
  PathCostConfig bad;
  bad.inflate_cells = -1;
  bad.straight_cost = 0;
  Validator check;
  bad.validate(check);
  EXPECT_EQ(check.issues().size(), 2u);
}

TEST(CostMap, OctileCostsOnAFreeGrid) {
  const OccupancyGrid grid = make_grid(5, 4, CellState::kFree);
  const GridGeometry& g = grid.geometry();
  CostMap map;
  map.compute(grid, g.index(1, 1), plain());
  EXPECT_EQ(map.start(), g.index(1, 1));
  for (int c = 0; c < g.size(); ++c) {
    const int dx = std::abs(g.cell_x(c) - 1), dy = std::abs(g.cell_y(c) - 1);
    EXPECT_DOUBLE_EQ(map.cost(c), 142.0 * std::min(dx, dy) + 100.0 * (std::max(dx, dy) - std::min(dx, dy)));
  }
}

TEST(CostMap, ProximityPenaltyCountsOutsideCellsAsOccupied) {
  const OccupancyGrid grid = make_grid(5, 5, CellState::kFree);
  const GridGeometry& g = grid.geometry();
  PathCostConfig config = plain();
  config.proximity_weight = 100;
  CostMap map;
  map.compute(grid, g.index(2, 2), config);
  // (2, 3): its 3x3 window is inside the grid and free
  EXPECT_NEAR(map.cost(g.index(2, 3)), 100.0, 1e-3);
  // (2, 4): 3 of its 9 window cells lie outside: 100 x (300 / 9)
  EXPECT_NEAR(map.cost(g.index(2, 4)), 200.0 + 100.0 * 300.0 / 9.0, 1e-2);
  // (4, 4) by the diagonal: 5 of 9 outside
  EXPECT_NEAR(map.cost(g.index(4, 4)), 284.0 + 100.0 * 500.0 / 9.0, 1e-2);

  // inflation: every cell of a (2r+1)^2 window touching an occupied cell pays inflated_cost
  OccupancyGrid walled = make_grid(7, 7, CellState::kFree);
  const GridGeometry& w = walled.geometry();
  walled.set_state(w.index(5, 3), CellState::kOccupied);
  config.proximity_weight = 0;
  config.inflated_cost = 2000;
  map.compute(walled, w.index(3, 3), config);
  EXPECT_NEAR(map.cost(w.index(2, 3)), 100.0, 1e-3);
  EXPECT_NEAR(map.cost(w.index(4, 3)), 2100.0, 1e-3);
}

TEST(CostMap, FullyUnknownSurroundingsCostAbout5000) {
  OccupancyGrid grid = make_grid(9, 9, CellState::kUnknown);
  const GridGeometry& g = grid.geometry();
  // a free line through unknown space: each window holds 7 free cells of 49 with r = 3
  for (int x = 0; x < 9; ++x) grid.set_state(g.index(x, 4), CellState::kFree);
  PathCostConfig config;
  config.inflated_cost = 0;
  CostMap map;
  map.compute(grid, g.index(4, 4), config);
  EXPECT_NEAR(map.cost(g.index(5, 4)) - 100.0, 100.0 * 50.0 * 42.0 / 49.0, 1e-2);
  EXPECT_FALSE(map.reachable(g.index(4, 5)));  // unknown cells are not traversable
}

TEST(CostMap, BlockedCellsAreUnreachable) {
  OccupancyGrid grid = make_grid(6, 5, CellState::kFree);
  const GridGeometry& g = grid.geometry();
  for (int y = 0; y < 5; ++y) grid.set_state(g.index(3, y), CellState::kOccupied);
  CostMap map;
  map.compute(grid, g.index(0, 2), plain());
  for (int c = 0; c < g.size(); ++c) EXPECT_EQ(map.reachable(c), g.cell_x(c) < 3) << c;
  EXPECT_TRUE(map.path_to(g.index(5, 2)).empty());
}

TEST(CostMap, NoCornerCutting) {
  OccupancyGrid grid = make_grid(3, 3, CellState::kFree);
  const GridGeometry& g = grid.geometry();
  grid.set_state(g.index(1, 0), CellState::kOccupied);
  CostMap map;
  map.compute(grid, g.index(0, 0), plain());
  EXPECT_DOUBLE_EQ(map.cost(g.index(1, 1)), 142.0);  // one blocked neighbour: diagonal allowed
  grid.set_state(g.index(0, 1), CellState::kOccupied);
  map.compute(grid, g.index(0, 0), plain());
  EXPECT_FALSE(map.reachable(g.index(1, 1)));  // squeezing between two blocked cells
  EXPECT_TRUE(map.reachable(g.index(0, 0)));
}

TEST(CostMap, StartCellIsAlwaysExpanded) {
  OccupancyGrid grid = make_grid(4, 4, CellState::kFree);
  const GridGeometry& g = grid.geometry();
  grid.set_state(g.index(1, 1), CellState::kUnknown);
  CostMap map;
  map.compute(grid, g.index(1, 1), plain());
  EXPECT_DOUBLE_EQ(map.cost(g.index(1, 1)), 0.0);
  EXPECT_DOUBLE_EQ(map.cost(g.index(3, 1)), 200.0);
}

TEST(CostMap, EarlyStopSettlesTheNearestTargetFirst) {
  const OccupancyGrid grid = make_grid(8, 8, CellState::kFree);
  const GridGeometry& g = grid.geometry();
  std::vector<std::uint8_t> targets(static_cast<std::size_t>(g.size()), 0);
  const int far = g.index(7, 0), near = g.index(0, 3);
  targets[static_cast<std::size_t>(far)] = 1;
  targets[static_cast<std::size_t>(near)] = 1;
  CostMap map;
  map.compute(grid, g.index(0, 0), plain(), targets, 1);
  EXPECT_EQ(map.settled_targets(), std::vector<int>{near});
  EXPECT_DOUBLE_EQ(map.max_target_cost(), 300.0);
  EXPECT_FALSE(map.reachable(far));  // not settled: no tentative cost is reported
  EXPECT_FALSE(map.reachable(g.index(7, 7)));
  EXPECT_EQ(map.path_to(near).size(), 4u);

  map.compute(grid, g.index(0, 0), plain(), targets, 0);
  EXPECT_EQ(map.settled_targets(), (std::vector<int>{near, far}));
  EXPECT_DOUBLE_EQ(map.max_target_cost(), 700.0);
  map.compute(grid, g.index(0, 0), plain(), targets, 5);  // more than marked: all of them
  EXPECT_EQ(map.settled_targets().size(), 2u);

  // an unreachable target: the search runs to exhaustion
  OccupancyGrid walled = make_grid(8, 8, CellState::kFree);
  for (int y = 0; y < 8; ++y) walled.set_state(g.index(5, y), CellState::kOccupied);
  map.compute(walled, g.index(0, 0), plain(), targets, 0);
  EXPECT_EQ(map.settled_targets(), std::vector<int>{near});
  EXPECT_TRUE(map.reachable(g.index(4, 7)));
  map.compute(walled, g.index(0, 0), plain());
  EXPECT_TRUE(map.settled_targets().empty());
  EXPECT_DOUBLE_EQ(map.max_target_cost(), 0.0);
}

TEST(CostMap, PathIsConnectedFromStartToGoal) {
  OccupancyGrid grid = make_grid(12, 10, CellState::kFree);
  const GridGeometry& g = grid.geometry();
  for (int y = 0; y < 8; ++y) grid.set_state(g.index(6, y), CellState::kOccupied);
  CostMap map;
  const int start = g.index(1, 1), goal = g.index(10, 2);
  map.compute(grid, start, PathCostConfig{});
  const std::vector<int> path = map.path_to(goal);
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.front(), start);
  EXPECT_EQ(path.back(), goal);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const int dx = std::abs(g.cell_x(path[i]) - g.cell_x(path[i - 1]));
    const int dy = std::abs(g.cell_y(path[i]) - g.cell_y(path[i - 1]));
    EXPECT_EQ(std::max(dx, dy), 1);
    EXPECT_EQ(grid.state(path[i]), CellState::kFree);
    EXPECT_LT(map.cost(path[i - 1]), map.cost(path[i]));
  }
  EXPECT_EQ(map.path_to(start), std::vector<int>{start});
}

TEST(CostMap, PenaltiesKeepAPathInTheCorridorCentre) {
  // corridor y = 1..5 between walls at y = 0 and y = 6
  OccupancyGrid grid = make_grid(24, 7, CellState::kFree);
  const GridGeometry& g = grid.geometry();
  for (int x = 0; x < 24; ++x) {
    grid.set_state(g.index(x, 0), CellState::kOccupied);
    grid.set_state(g.index(x, 6), CellState::kOccupied);
  }
  PathCostConfig config;
  config.inflate_cells = 2;
  CostMap map;
  map.compute(grid, g.index(2, 1), config);
  const std::vector<int> path = map.path_to(g.index(21, 1));
  ASSERT_FALSE(path.empty());
  for (int c : path) {
    if (g.cell_x(c) >= 6 && g.cell_x(c) <= 17) {
      EXPECT_EQ(g.cell_y(c), 3) << g.cell_x(c);
    }
  }
  // without penalties the straight line along the wall is as cheap as anything
  map.compute(grid, g.index(2, 1), plain());
  EXPECT_DOUBLE_EQ(map.cost(g.index(21, 1)), 1900.0);
}

TEST(CostMap, ReusedObjectGivesTheSameAnswer) {
  OccupancyGrid grid = make_grid(16, 16, CellState::kFree);
  const GridGeometry& g = grid.geometry();
  grid.set_state(g.index(8, 8), CellState::kOccupied);
  CostMap a, b;
  a.compute(grid, g.index(0, 0), PathCostConfig{});
  b.compute(grid, g.index(15, 15), PathCostConfig{});
  b.compute(grid, g.index(0, 0), PathCostConfig{});
  for (int c = 0; c < g.size(); ++c) EXPECT_EQ(a.cost(c), b.cost(c));
}

// The penalties and the cramped mask follow the grid's change log instead of being derived anew;
// a cost map kept across scans must give the costs of a fresh one, bit for bit.
TEST(CostMap, KeptAcrossScansItGivesTheCostsOfAFreshOne) {
  GridGeometry g;
  g.resolution = 0.1;
  g.width = 80;
  g.height = 60;
  OccupancyGrid grid(g, GridConfig{});
  LaserConfig laser;
  laser.beams = 90;
  laser.range_max = 3.0;
  PathCostConfig config;
  CostMap kept;
  kept.set_clearance(0.3);
  // scans from a robot walking along a line, the beams ending on a ring of "walls"
  for (int k = 0; k < 12; ++k) {
    LaserScan scan;
    scan.sensor_pose = {1.0 + 0.5 * k, 3.0, 0.3 * k};
    for (int i = 0; i < laser.beams; ++i) {
      scan.ranges.push_back(static_cast<float>(1.2 + 0.8 * std::abs(std::sin(0.37 * i + k))));
      scan.hit.push_back(i % 7 != 0);
    }
    grid.integrate(scan, laser);
    if (k == 5) grid.set_state(g.index(30, 30), CellState::kOccupied);
    const int start = g.index_at(scan.sensor_pose.x, scan.sensor_pose.y);
    kept.compute(grid, start, config);
    CostMap fresh;
    fresh.set_clearance(0.3);
    fresh.compute(grid, start, config);
    int reached = 0;
    for (int c = 0; c < g.size(); ++c) {
      ASSERT_EQ(kept.cost(c), fresh.cost(c)) << "scan " << k << " cell " << c;
      reached += fresh.reachable(c);
    }
    EXPECT_GT(reached, 50) << "scan " << k;
  }
  // other terms (or another grid) derive everything again
  PathCostConfig heavier = config;
  heavier.inflated_cost = 5000;
  const int start = g.index(20, 30);
  kept.compute(grid, start, heavier);
  CostMap fresh;
  fresh.set_clearance(0.3);
  fresh.compute(grid, start, heavier);
  for (int c = 0; c < g.size(); ++c) ASSERT_EQ(kept.cost(c), fresh.cost(c)) << c;
  const OccupancyGrid other = make_grid(80, 60, CellState::kFree);
  kept.compute(other, start, heavier);
  fresh.compute(other, start, heavier);
  for (int c = 0; c < g.size(); ++c) ASSERT_EQ(kept.cost(c), fresh.cost(c)) << c;
}


// Rooms of random walls and blobs, some unknown, some cells closed: a cost map that first checks
// whether any target can be reached (and skips the search where none can) must give the targets,
// and the cost of every cell, of one that always searches. That holds where the costs of a search
// that reached no target are computed only when asked for.
TEST(CostMap, TheReachabilityCheckChangesNoResult) {
  std::mt19937 random(7);
  int skipped = 0, searched = 0;
  for (int trial = 0; trial < 80; ++trial) {
    OccupancyGrid grid = make_grid(48, 40, CellState::kFree);
    const GridGeometry& g = grid.geometry();
    std::uniform_int_distribution<int> x_of(0, g.width - 1), y_of(0, g.height - 1);
    // walls across the grid with gaps of 2-9 cells, so that doors of every width come out
    for (int wall = 0; wall < 3; ++wall) {
      const bool vertical = random() % 2 == 0;
      const int at = vertical ? x_of(random) : y_of(random);
      const int gap = 2 + static_cast<int>(random() % 8), gap_at = static_cast<int>(random() % 30);
      for (int i = 0; i < (vertical ? g.height : g.width); ++i)
        if (i < gap_at || i >= gap_at + gap)
          grid.set_state(vertical ? g.index(at, i) : g.index(i, at), CellState::kOccupied);
    }
    for (int blob = 0; blob < 25; ++blob)
      grid.set_state(g.index(x_of(random), y_of(random)), random() % 3 == 0 ? CellState::kUnknown : CellState::kOccupied);
    std::vector<std::uint8_t> closed(static_cast<std::size_t>(g.size()), 0);
    for (int i = 0; i < 4; ++i) {
      const int cx = x_of(random), cy = y_of(random);
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx)
          if (g.in_bounds(cx + dx, cy + dy)) closed[static_cast<std::size_t>(g.index(cx + dx, cy + dy))] = 1;
    }
    std::vector<std::uint8_t> targets(static_cast<std::size_t>(g.size()), 0);
    for (int i = 0; i < 1 + trial % 4; ++i) targets[static_cast<std::size_t>(g.index(x_of(random), y_of(random)))] = 1;
    const double clearance = trial % 5 == 0 ? 0.0 : 0.15 + 0.05 * (trial % 4);
    const int stop_after = trial % 3;
    CostMap checked;
    checked.set_clearance(clearance);
    if (trial % 2 == 0) checked.set_closed(&closed);
    // one cost map asked from several starts in turn (it keeps what it can of the last check),
    // each answer against a fresh one that always searches
    for (int turn = 0; turn < 6; ++turn) {
      int start = g.index(x_of(random), y_of(random));
      while (grid.state(start) != CellState::kFree) start = g.index(x_of(random), y_of(random));
      if (turn == 3) targets[static_cast<std::size_t>(g.index(x_of(random), y_of(random)))] = 1;
      if (turn == 4) closed[static_cast<std::size_t>(start + 1 < g.size() ? start + 1 : start)] ^= 1;
      CostMap always;
      always.set_clearance(clearance);
      always.set_reachability_check(false);
      if (trial % 2 == 0) always.set_closed(&closed);
      checked.compute(grid, start, PathCostConfig{}, targets, stop_after);
      always.compute(grid, start, PathCostConfig{}, targets, stop_after);
      ASSERT_EQ(checked.settled_targets(), always.settled_targets()) << "trial " << trial << " turn " << turn;
      (checked.settled_targets().empty() ? skipped : searched) += 1;
      // the costs on every other turn only: a skipped search whose costs nobody read leaves nothing behind
      if (turn % 2 == 1) {
        for (int c = 0; c < g.size(); ++c)
          ASSERT_EQ(checked.cost(c), always.cost(c)) << "trial " << trial << " turn " << turn << " cell " << c;
        EXPECT_EQ(checked.path_to(g.index(1, 1)), always.path_to(g.index(1, 1))) << "trial " << trial;
      }
    }
  }
  // both kinds of search were met
  EXPECT_GT(skipped, 5);
  EXPECT_GT(searched, 5);
}

// A bucket of the search's queue is sorted only where a target may stop the search in it; every
// other bucket is settled in the order its cells came. Costs, parents (so paths) and the targets
// settled must be those of settling every bucket in sorted order, as a binary heap would: on a
// grid without penalties every octile cost ties with many others, so parents tie too.
TEST(CostMap, SettlingABucketUnsortedGivesTheCostsAndPathsOfASortedOne) {
  std::mt19937 random(11);
  int ties = 0;
  for (int trial = 0; trial < 60; ++trial) {
    OccupancyGrid grid = make_grid(40, 32, CellState::kFree);
    const GridGeometry& g = grid.geometry();
    std::uniform_int_distribution<int> x_of(0, g.width - 1), y_of(0, g.height - 1);
    for (int blob = 0; blob < 12 + trial % 30; ++blob)
      grid.set_state(g.index(x_of(random), y_of(random)), random() % 4 == 0 ? CellState::kUnknown : CellState::kOccupied);
    std::vector<std::uint8_t> targets(static_cast<std::size_t>(g.size()), 0);
    for (int i = 0; i < trial % 7; ++i) targets[static_cast<std::size_t>(g.index(x_of(random), y_of(random)))] = 1;
    const PathCostConfig config = trial % 2 == 0 ? plain() : PathCostConfig{};
    const double clearance = trial % 3 == 0 ? 0.0 : 0.2;
    const int stop_after = trial % 3;
    CostMap unsorted, sorted;
    sorted.set_bucket_sorting(true);
    for (CostMap* map : {&unsorted, &sorted}) map->set_clearance(clearance);
    for (int turn = 0; turn < 4; ++turn) {
      int start = g.index(x_of(random), y_of(random));
      while (grid.state(start) != CellState::kFree) start = g.index(x_of(random), y_of(random));
      unsorted.compute(grid, start, config, targets, stop_after);
      sorted.compute(grid, start, config, targets, stop_after);
      ASSERT_EQ(unsorted.settled_targets(), sorted.settled_targets()) << "trial " << trial << " turn " << turn;
      for (int c = 0; c < g.size(); ++c) {
        ASSERT_EQ(unsorted.cost(c), sorted.cost(c)) << "trial " << trial << " turn " << turn << " cell " << c;
        ASSERT_EQ(unsorted.path_to(c), sorted.path_to(c)) << "trial " << trial << " turn " << turn << " cell " << c;
        // a cell two neighbours reach at its cost (no penalties there): where the order of
        // settling could have shown in its parent
        if (trial % 2 == 0 && c != start && unsorted.reachable(c)) {
          int cheapest = 0;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int x = g.cell_x(c) + dx, y = g.cell_y(c) + dy;
              if ((dx == 0 && dy == 0) || !g.in_bounds(x, y) || !unsorted.reachable(g.index(x, y))) continue;
              const double step = dx != 0 && dy != 0 ? config.diagonal_cost : config.straight_cost;
              cheapest += unsorted.cost(g.index(x, y)) + step == unsorted.cost(c);
            }
          ties += cheapest > 1;
        }
      }
    }
  }
  EXPECT_GT(ties, 100);  // the tie-break was exercised
}

// Cost maps that search at once on several threads share the first one's penalties and cramped
// cells (CostMap::share_derived_cells_of): the same costs and paths as deriving their own, as the
// grid changes between searches; a source not prepared for the grid is refused.
TEST(CostMap, ASearchOnSharedDerivedCellsGivesTheCostsAndPathsOfItsOwn) {
  std::mt19937 random(5);
  OccupancyGrid grid = make_grid(40, 32, CellState::kFree);
  const GridGeometry& g = grid.geometry();
  std::uniform_int_distribution<int> x_of(0, g.width - 1), y_of(0, g.height - 1);
  const PathCostConfig config;
  CostMap source, sharing, own;
  for (CostMap* map : {&source, &sharing, &own}) map->set_clearance(0.2);
  sharing.share_derived_cells_of(&source);
  std::vector<std::uint8_t> targets(static_cast<std::size_t>(g.size()), 0);
  for (int i = 0; i < 3; ++i) targets[static_cast<std::size_t>(g.index(x_of(random), y_of(random)))] = 1;
  for (int turn = 0; turn < 12; ++turn) {
    for (int blob = 0; blob < 6; ++blob) grid.set_state(g.index(x_of(random), y_of(random)), CellState::kOccupied);
    int start = g.index(x_of(random), y_of(random));
    while (grid.state(start) != CellState::kFree) start = g.index(x_of(random), y_of(random));
    if (turn == 0) {
      EXPECT_THROW(sharing.compute(grid, start, config, targets, 1), std::logic_error);
    }
    source.prepare(grid, config);
    sharing.compute(grid, start, config, targets, turn % 3);
    own.compute(grid, start, config, targets, turn % 3);
    ASSERT_EQ(sharing.settled_targets(), own.settled_targets()) << "turn " << turn;
    for (int c = 0; c < g.size(); ++c) {
      ASSERT_EQ(sharing.cost(c), own.cost(c)) << "turn " << turn << " cell " << c;
      ASSERT_EQ(sharing.path_to(c), own.path_to(c)) << "turn " << turn << " cell " << c;
    }
  }
  source.set_clearance(0.3);  // another clearance derives other cramped cells
  source.prepare(grid, config);
  EXPECT_THROW(sharing.compute(grid, g.index(1, 1), config, targets, 1), std::logic_error);
}

// The costs a skipped search did not compute come from the grid it was asked about: asking after
// that grid changed is a mistake, and says so.
TEST(CostMap, ACostOfASkippedSearchAfterTheGridChangedIsRefused) {
  OccupancyGrid grid = make_grid(20, 10, CellState::kFree);
  const GridGeometry& g = grid.geometry();
  for (int y = 0; y < g.height; ++y) grid.set_state(g.index(10, y), CellState::kOccupied);
  std::vector<std::uint8_t> targets(static_cast<std::size_t>(g.size()), 0);
  targets[static_cast<std::size_t>(g.index(15, 5))] = 1;  // beyond the wall
  CostMap map;
  map.compute(grid, g.index(2, 5), plain(), targets, 1);
  EXPECT_TRUE(map.settled_targets().empty());
  EXPECT_FALSE(map.reachable(g.index(15, 5)));
  map.compute(grid, g.index(2, 5), plain(), targets, 1);
  grid.set_state(g.index(0, 0), CellState::kOccupied);
  EXPECT_THROW(map.cost(g.index(3, 5)), std::logic_error);
}

}  // namespace
}  // namespace explora

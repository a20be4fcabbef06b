#include "explora/occupancy_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <set>
#include <vector>

namespace explora {
namespace {

GridGeometry small_geometry() {
  GridGeometry g;
  g.origin_x = 0.0;
  g.origin_y = 0.0;
  g.resolution = 0.1;
  g.width = 40;
  g.height = 40;
  return g;
}

// a laser whose beams all point straight ahead
LaserConfig forward_laser(int beams) {
  LaserConfig laser;
  laser.beams = beams;
  laser.angle_min_deg = 0.0;
  laser.angle_max_deg = 0.0;
  laser.range_max = 6.0;
  laser.sigma = 0.1;
  return laser;
}

LaserScan scan_at(double x, double y, double theta, std::vector<float> ranges, std::vector<bool> hit) {
  LaserScan scan;
  scan.sensor_pose = {x, y, theta};
  scan.ranges = std::move(ranges);
  scan.hit = std::move(hit);
  return scan;
}

std::uint8_t percent_of(double l) { return static_cast<std::uint8_t>(std::lround(100.0 * (1.0 - 1.0 / (1.0 + std::exp(l))))); }

TEST(GridConfig, DefaultsValidateAndBadValuesAreReported) {
  Validator ok;
  GridConfig{}.validate(ok);
  EXPECT_TRUE(ok.ok());

  GridConfig bad;
  bad.resolution = 0.0;
  bad.model = "bayes";
  bad.log_odds_miss = 0.1;
  bad.counting_horizon = 300;
  Validator check;
  bad.validate(check);
  std::set<std::string> fields;
  for (const auto& issue : check.issues()) fields.insert(issue.field);
  EXPECT_EQ(fields, (std::set<std::string>{"resolution", "model", "log_odds_miss", "counting_horizon"}));
}

// grid.control_grid "plain": a cell an earlier pass drew free, at another drift, turns occupied
// after two scans that hit it; in the team's grid it is still free after four (five turn it)
TEST(GridConfig, TheControlGridForgetsAnOlderPassInAFewScans) {
  const GridConfig team;
  const GridConfig control = team.control_grid_config();
  EXPECT_EQ(control.log_odds_max, team.control_clamp);
  EXPECT_EQ(control.log_odds_min, -team.control_clamp);
  GridConfig loose = team;
  loose.control_clamp = 10.0;
  EXPECT_EQ(loose.control_grid_config().log_odds_max, team.log_odds_max) << "never wider than the team's clamps";
  OccupancyGrid team_grid(small_geometry(), team), control_grid(small_geometry(), control);
  const int cell = small_geometry().index(15, 5);
  for (OccupancyGrid* grid : {&team_grid, &control_grid})
    for (int k = 0; k < 20; ++k) grid->integrate(scan_at(0.55, 0.55, 0.0, {2.0f}, {false}), forward_laser(1));
  ASSERT_EQ(team_grid.state(cell), CellState::kFree);
  ASSERT_EQ(control_grid.state(cell), CellState::kFree);
  for (int k = 0; k < 2; ++k) control_grid.integrate(scan_at(0.55, 0.55, 0.0, {1.0f}, {true}), forward_laser(1));
  for (int k = 0; k < 4; ++k) team_grid.integrate(scan_at(0.55, 0.55, 0.0, {1.0f}, {true}), forward_laser(1));
  EXPECT_EQ(control_grid.state(cell), CellState::kOccupied);
  EXPECT_EQ(team_grid.state(cell), CellState::kFree);
}

// a bumper's contact (grid.bumper_contacts): a wall thinner than a cell lets beams through the
// rest of its cell; the contact keeps the cell occupied whatever they say
TEST(OccupancyGrid, ABumperContactStaysOccupiedThroughBeamsThatCrossIt) {
  for (const char* model : {"log-odds", "counting"}) {
    GridConfig config;
    config.model = model;
    OccupancyGrid grid(small_geometry(), config);
    const GridGeometry& g = grid.geometry();
    const int speck = g.index(10, 5);
    EXPECT_FALSE(grid.is_contact(speck));
    EXPECT_TRUE(grid.mark_contact(speck));
    EXPECT_FALSE(grid.mark_contact(speck)) << "marked once";
    EXPECT_TRUE(grid.is_contact(speck));
    EXPECT_EQ(grid.state(speck), CellState::kOccupied);
    EXPECT_EQ(grid.known_cells(), 1);
    // thirty scans through it and beyond: the cells around it turn free, it does not
    for (int k = 0; k < 30; ++k) grid.integrate(scan_at(0.55, 0.55, 0.0, {2.0f}, {false}), forward_laser(1));
    EXPECT_EQ(grid.state(speck), CellState::kOccupied) << model;
    EXPECT_GT(grid.percent(speck), 50) << model;
    EXPECT_EQ(grid.state(g.index(9, 5)), CellState::kFree) << model;
    EXPECT_EQ(grid.state(g.index(11, 5)), CellState::kFree) << model;
  }
}

// grid.release_contacts: the laser's evidence goes on beneath a contact, so that a team about to
// end can hand the marks it disputes back to it (a contact drawn at a drifted pose in a doorway)
TEST(OccupancyGrid, AContactKeepsTheLaserEvidenceBeneathItForARelease) {
  for (const char* model : {"log-odds", "counting"}) {
    GridConfig config;
    config.model = model;
    OccupancyGrid grid(small_geometry(), config);
    const GridGeometry& g = grid.geometry();
    const int speck = g.index(10, 5), wall = g.index(15, 5);
    ASSERT_TRUE(grid.mark_contact(speck));
    ASSERT_TRUE(grid.mark_contact(wall));
    const LaserScan through = scan_at(0.55, 0.55, 0.0, {1.0f}, {true});  // crosses the speck, hits the wall
    // from the strongest occupied evidence: a few misses do not dispute it (log-odds 4 - 5 x 0.4;
    // counting 28 of 33 hits)
    for (int k = 0; k < 5; ++k) grid.integrate(through, forward_laser(1));
    EXPECT_TRUE(grid.contacts_read_free().empty()) << model;
    for (int k = 0; k < 25; ++k) grid.integrate(through, forward_laser(1));
    EXPECT_EQ(grid.state(speck), CellState::kOccupied) << model << ": marked, whatever the laser says";
    EXPECT_EQ(grid.contacts_read_free(), std::vector<int>{speck}) << model << ": the wall is hit, not disputed";
    const std::uint64_t before = grid.stamp();
    grid.release_contacts({speck});
    EXPECT_NE(grid.stamp(), before);
    EXPECT_FALSE(grid.is_contact(speck));
    EXPECT_EQ(grid.state(speck), CellState::kFree) << model;
    EXPECT_LT(grid.percent(speck), 50) << model;
    EXPECT_TRUE(grid.is_contact(wall));
    // restored: marked again, as before the release
    grid.restore_contacts({speck});
    EXPECT_TRUE(grid.is_contact(speck));
    EXPECT_EQ(grid.state(speck), CellState::kOccupied) << model;
    for (int k = 0; k < 30; ++k) grid.integrate(through, forward_laser(1));
    EXPECT_EQ(grid.contacts_read_free(), std::vector<int>{speck}) << model << ": a restored mark may be asked again";
    // released, then touched again: marked for good
    grid.release_contacts({speck});
    EXPECT_TRUE(grid.mark_contact(speck));
    for (int k = 0; k < 30; ++k) grid.integrate(through, forward_laser(1));
    EXPECT_TRUE(grid.contacts_read_free().empty()) << model << ": released once";
    EXPECT_EQ(grid.state(speck), CellState::kOccupied) << model;
  }
}

TEST(OccupancyGrid, StartsUnknownAt50) {
  const OccupancyGrid grid(small_geometry(), GridConfig{});
  for (int c = 0; c < grid.geometry().size(); ++c) {
    EXPECT_EQ(grid.state(c), CellState::kUnknown);
    EXPECT_EQ(grid.percent(c), 50);
  }
  EXPECT_EQ(grid.known_cells(), 0);
}

TEST(OccupancyGrid, AxisBeamMarksCrossedCellsFreeAndEndOccupied) {
  OccupancyGrid grid(small_geometry(), GridConfig{});
  const GridGeometry& g = grid.geometry();
  // from the centre of cell (5, 5) 1 m along +x: cells x = 5..14 crossed, x = 15 hit
  grid.integrate(scan_at(0.55, 0.55, 0.0, {1.0f}, {true}), forward_laser(1));
  for (int c = 0; c < g.size(); ++c) {
    const int x = g.cell_x(c), y = g.cell_y(c);
    if (y == 5 && x >= 5 && x <= 14) {
      EXPECT_EQ(grid.state(c), CellState::kFree) << x;
      EXPECT_EQ(grid.percent(c), percent_of(-0.4));
    } else if (y == 5 && x == 15) {
      EXPECT_EQ(grid.state(c), CellState::kOccupied);
      EXPECT_EQ(grid.percent(c), percent_of(0.85));
    } else {
      EXPECT_EQ(grid.state(c), CellState::kUnknown) << x << "," << y;
    }
  }
  EXPECT_EQ(grid.known_cells(), 11);
}

TEST(OccupancyGrid, DiagonalBeamFollowsTheDiagonal) {
  OccupancyGrid grid(small_geometry(), GridConfig{});
  const GridGeometry& g = grid.geometry();
  grid.integrate(scan_at(0.55, 0.55, kPi / 4, {static_cast<float>(0.5 * std::sqrt(2.0))}, {true}), forward_laser(1));
  for (int k = 5; k < 10; ++k) EXPECT_EQ(grid.state(g.index(k, k)), CellState::kFree) << k;
  EXPECT_EQ(grid.state(g.index(10, 10)), CellState::kOccupied);
  EXPECT_EQ(grid.known_cells(), 6);
}

TEST(OccupancyGrid, SlantedBeamIsAConnectedLineCloseToTheRay) {
  OccupancyGrid grid(small_geometry(), GridConfig{});
  const GridGeometry& g = grid.geometry();
  const double theta = std::atan2(7.0, 23.0);
  const double x0 = 0.25, y0 = 0.35, range = 2.2;
  grid.integrate(scan_at(x0, y0, theta, {static_cast<float>(range)}, {true}), forward_laser(1));
  const int ex = g.world_to_cell_x(x0 + range * std::cos(theta)), ey = g.world_to_cell_y(y0 + range * std::sin(theta));
  const int sx = g.world_to_cell_x(x0), sy = g.world_to_cell_y(y0);
  EXPECT_EQ(grid.state(g.index(ex, ey)), CellState::kOccupied);
  // one cell per step of the major axis, each within a cell of the straight cell-to-cell line
  int free_cells = 0;
  for (int c = 0; c < g.size(); ++c) {
    if (grid.state(c) != CellState::kFree) continue;
    ++free_cells;
    const double x = g.cell_x(c), y = g.cell_y(c);
    const double t = (x - sx) / (ex - sx);
    EXPECT_LE(std::abs(y - (sy + t * (ey - sy))), 0.5 + 1e-9);
  }
  EXPECT_EQ(free_cells, std::max(std::abs(ex - sx), std::abs(ey - sy)));
}

TEST(OccupancyGrid, BeamWithoutEchoMarksNoObstacle) {
  OccupancyGrid grid(small_geometry(), GridConfig{});
  const GridGeometry& g = grid.geometry();
  grid.integrate(scan_at(0.55, 0.55, 0.0, {2.0f}, {false}), forward_laser(1));
  for (int c = 0; c < g.size(); ++c) EXPECT_NE(grid.state(c), CellState::kOccupied);
  EXPECT_EQ(grid.state(g.index(25, 5)), CellState::kFree);  // the end cell is cleared too
  EXPECT_EQ(grid.known_cells(), 21);
}

TEST(OccupancyGrid, BeamsLeavingTheGridAreClipped) {
  OccupancyGrid grid(small_geometry(), GridConfig{});
  grid.integrate(scan_at(0.15, 0.55, kPi, {6.0f}, {true}), forward_laser(1));
  EXPECT_EQ(grid.state(grid.geometry().index(1, 5)), CellState::kFree);
  EXPECT_EQ(grid.state(grid.geometry().index(0, 5)), CellState::kFree);
  EXPECT_EQ(grid.known_cells(), 2);
  // a sensor outside the grid whose beam enters it
  grid.integrate(scan_at(-1.0, 1.05, 0.0, {2.0f}, {true}), forward_laser(1));
  EXPECT_EQ(grid.state(grid.geometry().index(9, 10)), CellState::kFree);
  EXPECT_EQ(grid.state(grid.geometry().index(10, 10)), CellState::kOccupied);
}

TEST(OccupancyGrid, EachCellOncePerScanAndHitWinsOverMiss) {
  OccupancyGrid grid(small_geometry(), GridConfig{});
  const GridGeometry& g = grid.geometry();
  // beam 0 ends at x = 15, beam 1 crosses it and ends at x = 25
  grid.integrate(scan_at(0.55, 0.55, 0.0, {1.0f, 2.0f}, {true, true}), forward_laser(2));
  EXPECT_EQ(grid.state(g.index(15, 5)), CellState::kOccupied);
  EXPECT_EQ(grid.percent(g.index(15, 5)), percent_of(0.85));
  EXPECT_EQ(grid.percent(g.index(7, 5)), percent_of(-0.4));  // crossed twice, updated once
  EXPECT_EQ(grid.state(g.index(25, 5)), CellState::kOccupied);
}

TEST(OccupancyGrid, RepeatedScansConvergeToTheClamps) {
  OccupancyGrid grid(small_geometry(), GridConfig{});
  const GridGeometry& g = grid.geometry();
  for (int k = 0; k < 30; ++k) grid.integrate(scan_at(0.55, 0.55, 0.0, {1.0f}, {true}), forward_laser(1));
  EXPECT_EQ(grid.percent(g.index(10, 5)), percent_of(-4.0));
  EXPECT_EQ(grid.percent(g.index(15, 5)), percent_of(4.0));
  // evidence against an obstacle: the cell turns free again
  for (int k = 0; k < 30; ++k) grid.integrate(scan_at(0.55, 0.55, 0.0, {2.0f}, {false}), forward_laser(1));
  EXPECT_EQ(grid.state(g.index(15, 5)), CellState::kFree);
  EXPECT_EQ(grid.percent(g.index(15, 5)), percent_of(-4.0));
}

TEST(OccupancyGrid, PercentAgreesWithStateEverywhere) {
  OccupancyGrid grid(small_geometry(), GridConfig{});
  LaserConfig laser;
  laser.beams = 90;
  laser.angle_min_deg = -180;
  laser.angle_max_deg = 178;
  std::vector<float> ranges(90);
  std::vector<bool> hit(90);
  for (int k = 0; k < 6; ++k) {
    for (int i = 0; i < 90; ++i) {
      ranges[static_cast<std::size_t>(i)] = static_cast<float>(0.4 + 0.013 * ((i * 7 + k * 5) % 97));
      hit[static_cast<std::size_t>(i)] = (i + k) % 3 != 0;
    }
    grid.integrate(scan_at(2.0 + 0.03 * k, 2.0, 0.1 * k, ranges, hit), laser);
    for (int c = 0; c < grid.geometry().size(); ++c) {
      switch (grid.state(c)) {
        case CellState::kUnknown: EXPECT_EQ(grid.percent(c), 50); break;
        case CellState::kFree: EXPECT_LT(grid.percent(c), 50); break;
        case CellState::kOccupied: EXPECT_GT(grid.percent(c), 50); break;
      }
    }
  }
}

TEST(OccupancyGrid, TakeChangedListsEachChangedCellOnce) {
  OccupancyGrid grid(small_geometry(), GridConfig{});
  grid.integrate(scan_at(0.55, 0.55, 0.0, {1.0f}, {true}), forward_laser(1));
  grid.integrate(scan_at(0.55, 0.55, 0.0, {1.0f}, {true}), forward_laser(1));
  std::vector<int> changed = grid.take_changed();
  EXPECT_EQ(changed.size(), 11u);
  EXPECT_EQ(std::set<int>(changed.begin(), changed.end()).size(), 11u);
  EXPECT_TRUE(grid.take_changed().empty());
  grid.integrate(scan_at(0.55, 0.55, 0.0, {1.0f}, {true}), forward_laser(1));
  EXPECT_TRUE(grid.take_changed().empty());  // no state changed
}

TEST(OccupancyGrid, ItsChangeLogBoundsWhatChangedSinceAStamp) {
  OccupancyGrid grid(small_geometry(), GridConfig{});
  const std::uint64_t empty = grid.stamp();
  std::vector<CellRect> changes;
  EXPECT_TRUE(grid.changes_since(empty, changes));
  EXPECT_TRUE(changes.empty());
  // a beam from (0.55, 0.55) along +x for 1 m: cells x 5..15 of row 5 change
  grid.integrate(scan_at(0.55, 0.55, 0.0, {1.0f}, {true}), forward_laser(1));
  const std::uint64_t after_one = grid.stamp();
  EXPECT_NE(after_one, empty);
  ASSERT_TRUE(grid.changes_since(empty, changes));
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0], (CellRect{5, 5, 15, 5}));
  // a cell set by hand is a change of its own
  grid.set_state(small_geometry().index(30, 20), CellState::kOccupied);
  changes.clear();
  ASSERT_TRUE(grid.changes_since(after_one, changes));
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0], (CellRect{30, 20, 30, 20}));
  // a copy holds the same cells, so it keeps the stamp and the log
  const OccupancyGrid copy = grid;
  EXPECT_EQ(copy.stamp(), grid.stamp());
  // a stamp of another grid is not in this one's history
  const OccupancyGrid other(small_geometry(), GridConfig{});
  changes.clear();
  EXPECT_FALSE(grid.changes_since(other.stamp(), changes));
}

TEST(OccupancyGrid, AScanThatChangesNothingKeepsTheStamp) {
  GridConfig config;
  OccupancyGrid grid(small_geometry(), config);
  // enough scans to clamp every cell of the beam: further ones change no percent or state
  for (int i = 0; i < 40; ++i) grid.integrate(scan_at(0.55, 0.55, 0.0, {1.0f}, {true}), forward_laser(1));
  const std::uint64_t saturated = grid.stamp();
  grid.integrate(scan_at(0.55, 0.55, 0.0, {1.0f}, {true}), forward_laser(1));
  EXPECT_EQ(grid.stamp(), saturated);
}

TEST(OccupancyGrid, AChangeLogThatDoesNotReachBackSaysSo) {
  OccupancyGrid grid(small_geometry(), GridConfig{});
  const std::uint64_t first = grid.stamp();
  for (int i = 0; i < 1000; ++i) grid.set_state(i % small_geometry().size(), i % 2 ? CellState::kFree : CellState::kOccupied);
  std::vector<CellRect> changes;
  EXPECT_FALSE(grid.changes_since(first, changes));
}

TEST(OccupancyGrid, CopyCellsTakesTheRectanglesButNotTheSkippedCellsInOneChange) {
  const GridGeometry g = small_geometry();
  OccupancyGrid source(g, GridConfig{}), copy(g, GridConfig{});
  source.assign({{g.index(2, 2), 3.0f, true}, {g.index(3, 2), -2.0f, true}, {g.index(4, 2), 1.0f, true}});
  source.mark_contact(g.index(5, 2));
  std::vector<std::uint8_t> skip(static_cast<std::size_t>(g.size()), 0);
  skip[static_cast<std::size_t>(g.index(4, 2))] = 1;
  const std::uint64_t before = copy.stamp();
  copy.copy_cells(source, {CellRect{2, 2, 3, 2}, CellRect{4, 2, 5, 2}}, skip);
  EXPECT_NE(copy.stamp(), before);
  std::vector<CellRect> changed;
  ASSERT_TRUE(copy.changes_since(before, changed));
  ASSERT_EQ(changed.size(), 1u);
  EXPECT_EQ(changed[0], (CellRect{2, 2, 5, 2}));
  for (int x : {2, 3, 5}) {
    EXPECT_EQ(copy.state(g.index(x, 2)), source.state(g.index(x, 2))) << x;
    EXPECT_EQ(copy.percent(g.index(x, 2)), source.percent(g.index(x, 2))) << x;
  }
  EXPECT_TRUE(copy.is_contact(g.index(5, 2)));
  EXPECT_EQ(copy.state(g.index(4, 2)), CellState::kUnknown);  // skipped
  EXPECT_EQ(copy.known_cells(), 3);
}

TEST(OccupancyGrid, SetStateMakesHandMadeMaps) {
  OccupancyGrid grid(small_geometry(), GridConfig{});
  grid.set_state(3, CellState::kFree);
  grid.set_state(4, CellState::kOccupied);
  EXPECT_EQ(grid.known_cells(), 2);
  EXPECT_LT(grid.percent(3), 50);
  EXPECT_GT(grid.percent(4), 50);
  grid.set_state(4, CellState::kUnknown);
  EXPECT_EQ(grid.percent(4), 50);
  EXPECT_EQ(grid.known_cells(), 1);
}

GridConfig counting() {
  GridConfig config;
  config.model = "counting";
  config.counting_horizon = 33;
  return config;
}

TEST(OccupancyGridCounting, SparesTheCellsBeforeTheEndpoint) {
  OccupancyGrid grid(small_geometry(), counting());
  const GridGeometry& g = grid.geometry();
  // range 1 m: markCells = floor(0.1 * 1 / 0.1) + 1 = 2, so x = 5..13 are crossed, 14 is spared
  grid.integrate(scan_at(0.55, 0.55, 0.0, {1.0f}, {true}), forward_laser(1));
  for (int x = 5; x <= 13; ++x) {
    EXPECT_EQ(grid.state(g.index(x, 5)), CellState::kFree) << x;
    EXPECT_EQ(grid.percent(g.index(x, 5)), 0);
  }
  EXPECT_EQ(grid.state(g.index(14, 5)), CellState::kUnknown);
  EXPECT_EQ(grid.state(g.index(15, 5)), CellState::kOccupied);
  EXPECT_EQ(grid.percent(g.index(15, 5)), 100);
}

TEST(OccupancyGridCounting, LongReadingsMarkNoObstacle) {
  OccupancyGrid grid(small_geometry(), counting());
  // 5.5 m >= range_max (1 - sigma) = 5.4 m
  grid.integrate(scan_at(0.55, 0.55, 0.0, {5.5f}, {true}), forward_laser(1));
  for (int c = 0; c < grid.geometry().size(); ++c) EXPECT_NE(grid.state(c), CellState::kOccupied);
}

TEST(OccupancyGridCounting, HalfCountsAsOccupiedAndHorizonForgets) {
  OccupancyGrid grid(small_geometry(), counting());
  const int cell = grid.geometry().index(15, 5);
  grid.integrate(scan_at(0.55, 0.55, 0.0, {1.0f}, {true}), forward_laser(1));  // occ 1 / total 1
  grid.integrate(scan_at(0.55, 0.55, 0.0, {2.0f}, {true}), forward_laser(1));  // crossed: 1 / 2
  EXPECT_EQ(grid.state(cell), CellState::kOccupied);
  EXPECT_EQ(grid.percent(cell), 51);  // never 50 when known

  OccupancyGrid sat(small_geometry(), counting());
  for (int k = 0; k < 40; ++k) sat.integrate(scan_at(0.55, 0.55, 0.0, {1.0f}, {true}), forward_laser(1));
  EXPECT_EQ(sat.percent(cell), 100);  // 33 / 33
  // saturated: each crossing removes a hit; 17 / 33 is still occupied, 16 / 33 is free
  for (int k = 0; k < 16; ++k) sat.integrate(scan_at(0.55, 0.55, 0.0, {2.0f}, {true}), forward_laser(1));
  EXPECT_EQ(sat.state(cell), CellState::kOccupied);
  EXPECT_EQ(sat.percent(cell), 52);
  sat.integrate(scan_at(0.55, 0.55, 0.0, {2.0f}, {true}), forward_laser(1));
  EXPECT_EQ(sat.state(cell), CellState::kFree);
  EXPECT_EQ(sat.percent(cell), 48);
}

}  // namespace
}  // namespace explora

#include "explora/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace explora {
namespace {

GridGeometry tiny() {
  GridGeometry g;
  g.width = 10;
  g.height = 1;
  return g;
}

// one beam along the row: cells 0..k-1 free, cell k occupied when it hits
LaserScan beam_scan(double range, bool hit) {
  LaserScan s;
  s.sensor_pose = {0.05, 0.05, 0.0};
  s.ranges = {static_cast<float>(range)};
  s.hit = {hit};
  return s;
}

LaserConfig one_beam() {
  LaserConfig l;
  l.beams = 1;
  l.angle_min_deg = 0;
  l.angle_max_deg = 0;
  return l;
}

TEST(Metrics, ExploredFractionCountsKnownReachableCells) {
  OccupancyGrid grid(tiny(), GridConfig{});
  std::vector<std::uint8_t> reachable(10, 1);
  reachable[9] = 0;
  EXPECT_EQ(explored_fraction(reachable, grid), 0.0);
  grid.integrate(beam_scan(0.42, true), one_beam());  // cells 0..3 free, 4 occupied
  EXPECT_NEAR(explored_fraction(reachable, grid), 5.0 / 9.0, 1e-12);
}

TEST(Metrics, OccupancyAccuracyAgainstTruth) {
  OccupancyGrid grid(tiny(), GridConfig{});
  grid.integrate(beam_scan(0.42, true), one_beam());
  std::vector<std::uint8_t> truth(10, 0);
  truth[4] = 1;
  EXPECT_DOUBLE_EQ(occupancy_accuracy(truth, grid, 0), 1.0);
  truth[4] = 0;
  truth[6] = 1;  // the wall is two cells away: wrong at tolerance 1, right at 2
  EXPECT_DOUBLE_EQ(occupancy_accuracy(truth, grid, 1), 4.0 / 5.0);
  EXPECT_DOUBLE_EQ(occupancy_accuracy(truth, grid, 2), 1.0);
}

TEST(Metrics, JsonHasNullForMissingValues) {
  TrialResult r;
  r.status = "finished";
  const auto j = r.to_json();
  EXPECT_TRUE(j["map_error_rms_m"].is_null());
  EXPECT_EQ(j["status"], "finished");
  EXPECT_TRUE(j.contains("exploration_time_s"));
}

}  // namespace
}  // namespace explora

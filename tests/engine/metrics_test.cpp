#include "explora/metrics.h"

#include "explora/scenario.h"
#include "explora/slam.h"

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

namespace explora {
namespace {

TEST(Metrics, MapErrorByTrueIdentity) {
  std::vector<Landmark> truth = {{0, {0, 0, 1}}, {1, {5, 0, 1}}, {7, {0, 5, 1}}};
  std::vector<LandmarkEstimate> est(4);
  est[0].true_id = 0;
  est[0].position = {0.3, 0.4, 1};  // error 0.5
  est[1].true_id = 1;
  est[1].position = {5, 0, 1};      // error 0
  est[2].true_id = 1;
  est[2].position = {5, 1, 1};      // a duplicate, error 1
  est[3].true_id = 42;              // no such true landmark: not counted
  const MapError e = landmark_map_error(est, truth);
  EXPECT_EQ(e.mapped, 3);
  EXPECT_EQ(e.duplicates, 1);
  EXPECT_NEAR(e.mean_m, 0.5, 1e-12);
  EXPECT_NEAR(e.rms_m, std::sqrt((0.25 + 0 + 1) / 3), 1e-12);
  EXPECT_NEAR(e.mrxt, std::sqrt(0.5), 1e-12);  // square root of the mean error (reference 2.8)
  EXPECT_NEAR(e.median_m, 0.5, 1e-12);
  EXPECT_NEAR(e.max_m, 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(landmark_map_error({}, truth).rms_m));
}

}  // namespace
}  // namespace explora

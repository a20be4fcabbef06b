// Full trials with the EKF back end: the map and pose metrics the store records are sensible.
#include <gtest/gtest.h>

#include "explora/store.h"
#include "explora/trial.h"

namespace explora {
namespace {

TEST(EkfTrial, ThreeRobotsMapMostLandmarksTheySaw) {
  const Scenario scenario = load_scenario("small");
  TrialConfig c;
  c.robots = 3;
  c.seed = 1;
  c.slam.backend = "ekf";
  const TrialResult r = run_trial(scenario, c);
  ASSERT_EQ(r.status, "finished") << r.reason;
  EXPECT_EQ(r.termination, "done") << r.reason;
  const TrialMetrics& m = r.metrics;
  ASSERT_GT(m.landmarks_seen, 20);
  // any sighting may start a landmark (slam.ekf.new_landmark_max_depth is 5 m, the camera's range),
  // and none is mapped twice
  EXPECT_GE(m.landmarks_mapped - m.landmark_duplicates, 0.6 * m.landmarks_seen);
  EXPECT_LE(m.landmarks_mapped, 1.05 * m.landmarks_seen);
  // stereo depth noise is 0.03 m at 1 m and 0.13 m at 2 m (reference 1.4); landmarks are seen from
  // 0.5-5 m and averaged over many sightings, so a sound filter stays well under 0.3 m
  EXPECT_LT(m.map_error_rms_m, 0.5);
  EXPECT_LT(m.ate_rms_m, 0.3);
  // an honest covariance (docs/slam.md): the pose NEES near its 3 degrees of freedom, and about
  // 95 % of the robot-steps inside the two-sided 95 % bounds (3.3 and 0.97 here)
  EXPECT_LT(m.nees_mean, 4.5);
  EXPECT_GT(m.nees_in_bounds_fraction, 0.85);
  EXPECT_LT(m.nis_mean, 2.0);  // innovations are consistent: about 1 per degree of freedom
  EXPECT_NEAR(m.map_error_mrxt, std::sqrt(m.map_error_mean_m), 1e-12);
  EXPECT_GE(m.explored_fraction, 0.9);
}

}  // namespace
}  // namespace explora

// The Monte-Carlo consistency check (Bailey et al. 2006) of the EKF back end: one trajectory,
// 50 runs with fresh noise, the run-averaged pose NEES inside its 95 % band on at least 90 % of
// the steps (issue 16's target). The reference trajectory and the determinism of the runs are
// checked too.
#include "explora/consistency.h"

#include <gtest/gtest.h>

#include <cmath>

#include "explora/robot.h"

namespace explora {
namespace {

TrialConfig known_ekf(int robots) {
  TrialConfig c;
  c.robots = robots;
  c.seed = 1;
  c.slam.backend = "ekf";
  c.slam.ekf.association = "known";
  return c;
}

TEST(ReferenceTrajectory, DrivesTheExploredPathBackAndForthAtTheRobotsSpeedLimits) {
  const Scenario scenario = load_scenario("small");
  TrialConfig c = known_ekf(1);
  const double duration = 400.0;  // longer than 1 robot takes to explore `small` (about 150 s)
  const Trajectory t = reference_trajectory(scenario, c, duration);
  ASSERT_EQ(t.size(), static_cast<std::size_t>(duration / c.simulation.dt) + 1);
  int turns_in_place = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    const OdometryIncrement inc = odometry_increment(t[k - 1][0], t[k][0]);
    // every step is one the robot could drive: no jump in position or heading
    EXPECT_LE(inc.trans, c.robot.v_max * c.simulation.dt + 1e-9) << "step " << k;
    EXPECT_LE(std::abs(wrap_angle(t[k][0].theta - t[k - 1][0].theta)), c.robot.w_max * c.simulation.dt + 1e-9)
        << "step " << k;
    turns_in_place += inc.trans < 1e-12 && std::abs(inc.rot1) > 1e-6;
  }
  // at least the turn round at the end of the explored path (about 26 steps of w_max dt)
  EXPECT_GE(turns_in_place, 25);
}

TEST(Consistency, SameResultWithOneOrTwoThreads) {
  const Scenario scenario = load_scenario("small");
  const TrialConfig c = known_ekf(1);
  const Trajectory t = reference_trajectory(scenario, c, 40.0);
  ConsistencyOptions o;
  o.runs = 4;
  o.threads = 1;
  const ConsistencyResult one = run_consistency(scenario, c, t, o);
  o.threads = 2;
  const ConsistencyResult two = run_consistency(scenario, c, t, o);
  ASSERT_EQ(one.mean_nees.size(), two.mean_nees.size());
  for (std::size_t i = 0; i < one.mean_nees.size(); ++i)
    if (!std::isnan(one.mean_nees[i])) EXPECT_EQ(one.mean_nees[i], two.mean_nees[i]) << i;
  EXPECT_EQ(one.nees_mean, two.nees_mean);
}

TEST(Consistency, BandIsTheChiSquareQuantilesOfTheRunSum) {
  const Scenario scenario = load_scenario("small");
  const TrialConfig c = known_ekf(1);
  ConsistencyOptions o;
  o.runs = 50;
  const ConsistencyResult r = run_consistency(scenario, c, reference_trajectory(scenario, c, 1.0), o);
  // chi2(150) quantiles 0.025 and 0.975 are 117.10 and 186.70
  EXPECT_NEAR(r.band_lo, 117.0980 / 50, 1e-3);
  EXPECT_NEAR(r.band_hi, 186.6725 / 50, 1e-3);
}

// issue 16, item 1: 1 robot on `small` for 300 s, known association, 50 runs
TEST(Consistency, EkfDefaultsAreConsistentOneRobotOnSmall) {
  const Scenario scenario = load_scenario("small");
  const TrialConfig c = known_ekf(1);
  ConsistencyOptions o;
  o.runs = 50;
  o.duration_s = 300.0;
  const ConsistencyResult r = run_consistency(scenario, c, reference_trajectory(scenario, c, o.duration_s), o);
  EXPECT_GE(r.fraction_in_band, 0.9) << "mean NEES " << r.nees_mean;
  EXPECT_LT(r.nees_mean, 4.0);
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(std::abs(r.normalised_error_mean[a]), 0.3) << "axis " << a;
    EXPECT_LT(r.normalised_error_rms[a], 1.3) << "axis " << a;
  }
}

}  // namespace
}  // namespace explora

#include "explora/laser.h"

#include <gtest/gtest.h>

#include <cmath>

#include "explora/world.h"
#include "support/worlds.h"

namespace explora {
namespace {

using testing::box_scenario;

TEST(Laser, BeamAnglesAreEvenlySpacedInclusive) {
  LaserConfig c;
  EXPECT_NEAR(c.angle(0), -120.0 * kPi / 180, 1e-12);
  EXPECT_NEAR(c.angle(299), 120.0 * kPi / 180, 1e-12);
  EXPECT_NEAR(c.angle(1) - c.angle(0), 240.0 / 299 * kPi / 180, 1e-12);
  c.beams = 1;
  EXPECT_NEAR(c.angle(0), -120.0 * kPi / 180, 1e-12);
}

TEST(Laser, NoiselessRangesMatchWallDistances) {
  const Scenario s = box_scenario(10.0, 8.0);
  const World world(s, 0.1, 0.5);
  LaserConfig c;
  c.beams = 3;
  c.angle_min_deg = -90;
  c.angle_max_deg = 90;
  c.sigma = 0.0;
  c.range_max = 20.0;
  c.offset_x = 0.2;
  Rng rng(1);
  LaserScan scan;
  simulate_laser(world, {5.0, 4.0, 0.0}, c, rng, scan);
  ASSERT_EQ(scan.ranges.size(), 3u);
  // the sensor sits at (5.2, 4): 4 m to either side wall, 4.8 m ahead
  EXPECT_NEAR(scan.ranges[0], 4.0, 1e-5);
  EXPECT_NEAR(scan.ranges[1], 4.8, 1e-5);
  EXPECT_NEAR(scan.ranges[2], 4.0, 1e-5);
  EXPECT_TRUE(scan.hit[0] && scan.hit[1] && scan.hit[2]);
  EXPECT_NEAR(scan.sensor_pose.x, 5.2, 1e-12);
  EXPECT_NEAR(scan.sensor_pose.y, 4.0, 1e-12);
  // facing +y the offset moves the sensor up
  simulate_laser(world, {5.0, 4.0, kPi / 2}, c, rng, scan);
  EXPECT_NEAR(scan.sensor_pose.y, 4.2, 1e-12);
  EXPECT_NEAR(scan.ranges[1], 3.8, 1e-5);
}

TEST(Laser, NoEchoGivesMaxRangeAndTooCloseGivesMinRange) {
  const Scenario s = box_scenario(10.0, 8.0);
  const World world(s, 0.1, 0.5);
  LaserConfig c;
  c.beams = 2;
  c.angle_min_deg = 0;
  c.angle_max_deg = 180;
  c.range_min = 0.5;
  c.range_max = 3.0;
  Rng rng(2);
  LaserScan scan;
  // 0.3 m from the left wall, 9.7 m from the right one
  simulate_laser(world, {0.3, 4.0, 0.0}, c, rng, scan);
  EXPECT_FLOAT_EQ(scan.ranges[0], 3.0f);
  EXPECT_FALSE(scan.hit[0]);
  EXPECT_FLOAT_EQ(scan.ranges[1], 0.5f);
  EXPECT_FALSE(scan.hit[1]);
}

TEST(Laser, LinearRangeNoiseStddevIsSigmaTimesRangeOverThree) {
  const Scenario s = box_scenario(10.0, 8.0);
  const World world(s, 0.1, 0.5);
  LaserConfig c;
  c.beams = 1;
  c.angle_min_deg = 0;
  c.angle_max_deg = 0;
  c.sigma = 0.1;
  c.noise_form = "linear";
  c.range_max = 6.0;
  Rng rng(3);
  LaserScan scan;
  const int n = 20000;
  double s1 = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    simulate_laser(world, {5.0, 4.0, 0.0}, c, rng, scan);  // wall 5 m ahead
    const double e = scan.ranges[0] - 5.0;
    s1 += e;
    s2 += e * e;
  }
  const double want = 0.1 * 5.0 / 3.0;
  const double mean = s1 / n, sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(sd / want, 1.0, 0.03);                   // 6 relative standard errors
  EXPECT_NEAR(mean, 0.0, 5 * want / std::sqrt(n));
}

TEST(Laser, SquaredRangeNoiseStddevIsTheSquareOfSigmaTimesRangeOverThree) {
  const Scenario s = box_scenario(10.0, 8.0);
  const World world(s, 0.1, 0.5);
  LaserConfig c;
  c.beams = 1;
  c.angle_min_deg = 0;
  c.angle_max_deg = 0;
  c.sigma = 0.1;
  c.noise_form = "squared";  // the original tool: (sigma r / 3)^2 as the std-dev
  c.range_max = 6.0;
  Rng rng(3);
  LaserScan scan;
  const int n = 20000;
  double s1 = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    simulate_laser(world, {5.0, 4.0, 0.0}, c, rng, scan);  // wall 5 m ahead
    const double e = scan.ranges[0] - 5.0;
    s1 += e;
    s2 += e * e;
  }
  const double want = (0.1 * 5.0 / 3.0) * (0.1 * 5.0 / 3.0);
  const double mean = s1 / n, sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(sd / want, 1.0, 0.03);                   // 6 relative standard errors
  EXPECT_NEAR(mean, 0.0, 5 * want / std::sqrt(n));
}

TEST(Laser, ValidationRejectsBadRanges) {
  LaserConfig c;
  c.beams = 0;
  c.range_max = -1.0;
  Validator v("laser");
  c.validate(v);
  ASSERT_GE(v.issues().size(), 2u);
  EXPECT_EQ(v.issues()[0].field, "laser.beams");
  Validator ok;
  LaserConfig().validate(ok);
  EXPECT_TRUE(ok.ok());
}

}  // namespace
}  // namespace explora

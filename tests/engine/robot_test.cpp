#include "explora/robot.h"

#include <gtest/gtest.h>

#include <cmath>

namespace explora {
namespace {

TEST(Robot, UnicycleStraightLineMatchesClosedForm) {
  Pose2 p{1.0, 2.0, 0.3};
  for (int i = 0; i < 10; ++i) p = unicycle_step(p, 0.35, 0.0, 0.5);
  EXPECT_NEAR(p.x, 1.0 + 10 * 0.175 * std::cos(0.3), 1e-12);
  EXPECT_NEAR(p.y, 2.0 + 10 * 0.175 * std::sin(0.3), 1e-12);
  EXPECT_NEAR(p.theta, 0.3, 1e-15);
}

TEST(Robot, UnicyclePureRotationStaysPutAndWraps) {
  Pose2 p{1.0, 2.0, 3.1};
  p = unicycle_step(p, 0.0, 0.25, 0.5);
  EXPECT_DOUBLE_EQ(p.x, 1.0);
  EXPECT_DOUBLE_EQ(p.y, 2.0);
  EXPECT_NEAR(p.theta, 3.225 - 2 * kPi, 1e-12);  // wrapped into (-pi, pi]
}

TEST(Robot, UnicycleUsesTheMidPointHeading) {
  // one step of v, w from heading 0 moves along heading w dt / 2 by v dt
  const Pose2 p = unicycle_step({0.0, 0.0, 0.0}, 0.3, 0.2, 0.5);
  EXPECT_NEAR(p.x, 0.15 * std::cos(0.05), 1e-12);
  EXPECT_NEAR(p.y, 0.15 * std::sin(0.05), 1e-12);
  EXPECT_NEAR(p.theta, 0.1, 1e-12);
}

TEST(Robot, IncrementRoundTripsBetweenPoses) {
  Rng rng(3);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 from{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-kPi, kPi)};
    const Pose2 to{from.x + rng.uniform(-1, 1), from.y + rng.uniform(-1, 1), rng.uniform(-kPi, kPi)};
    const OdometryIncrement inc = odometry_increment(from, to);
    EXPECT_GE(inc.trans, 0.0);
    EXPECT_LE(std::abs(inc.rot1), kPi);
    EXPECT_LE(std::abs(inc.rot2), kPi);
    const Pose2 back = apply_increment(from, inc);
    ASSERT_NEAR(back.x, to.x, 1e-12);
    ASSERT_NEAR(back.y, to.y, 1e-12);
    ASSERT_NEAR(wrap_angle(back.theta - to.theta), 0.0, 1e-12);
  }
}

TEST(Robot, ReversingIsANegativeTranslationWithSmallRotations) {
  // the bumper's back-off: 0.05 m straight back
  const Pose2 from{1.0, 1.0, 0.4};
  const Pose2 to{1.0 - 0.05 * std::cos(0.4), 1.0 - 0.05 * std::sin(0.4), 0.4};
  const OdometryIncrement turn = odometry_increment(from, to);
  EXPECT_NEAR(std::abs(turn.rot1), kPi, 1e-9);  // read as a half turn, a drive and a half turn back
  const OdometryIncrement neg = odometry_increment(from, to, true);
  EXPECT_NEAR(neg.trans, -0.05, 1e-12);
  EXPECT_NEAR(neg.rot1, 0.0, 1e-9);
  EXPECT_NEAR(neg.rot2, 0.0, 1e-9);
  const Pose2 back = apply_increment(from, neg);
  EXPECT_NEAR(back.x, to.x, 1e-12);
  EXPECT_NEAR(back.y, to.y, 1e-12);
  // the rotation noise of the half-turn reading is alpha1 pi a step; backwards it stays small
  const OdometryConfig c;
  EXPECT_GT(odometry_noise_stddev(turn, c).x(), 0.12);
  EXPECT_LT(odometry_noise_stddev(neg, c).x(), 0.01);
  // forward motion reads the same either way
  const Pose2 ahead{1.0 + 0.05 * std::cos(0.4), 1.0 + 0.05 * std::sin(0.4), 0.45};
  const OdometryIncrement f1 = odometry_increment(from, ahead), f2 = odometry_increment(from, ahead, true);
  EXPECT_EQ(f1.trans, f2.trans);
  EXPECT_EQ(f1.rot1, f2.rot1);
  EXPECT_EQ(f1.rot2, f2.rot2);
}

TEST(Robot, IncrementOfPureRotationPutsTheTurnInRot1) {
  const OdometryIncrement inc = odometry_increment({1.0, 1.0, 3.0}, {1.0, 1.0, -3.0});
  EXPECT_DOUBLE_EQ(inc.trans, 0.0);
  EXPECT_NEAR(inc.rot1, 2 * kPi - 6.0, 1e-12);  // the short way round
  EXPECT_DOUBLE_EQ(inc.rot2, 0.0);
}

TEST(Robot, NoiseStddevFollowsBothForms) {
  OdometryConfig c;
  c.alpha1 = 0.1;
  c.alpha2 = 0.2;
  c.alpha3 = 0.3;
  c.alpha4 = 0.4;
  const OdometryIncrement inc{0.5, 2.0, -0.25};
  const Eigen::Vector3d lin = odometry_noise_stddev(inc, c);
  EXPECT_NEAR(lin.x(), 0.1 * 0.5 + 0.2 * 2.0, 1e-15);
  EXPECT_NEAR(lin.y(), 0.3 * 2.0 + 0.4 * 0.25, 1e-15);
  EXPECT_NEAR(lin.z(), 0.1 * 0.25 + 0.2 * 2.0, 1e-15);
  c.noise_form = "variance";
  const Eigen::Vector3d var = odometry_noise_stddev(inc, c);
  EXPECT_NEAR(var.x(), std::sqrt(0.1 * 0.25 + 0.2 * 4.0), 1e-15);
  EXPECT_NEAR(var.y(), std::sqrt(0.3 * 4.0 + 0.4 * (0.25 + 0.0625)), 1e-15);
  EXPECT_NEAR(var.z(), std::sqrt(0.1 * 0.0625 + 0.2 * 4.0), 1e-15);
}

TEST(Robot, SampledOdometryErrorsHaveTheModelStddevs) {
  for (const char* form : {"std-linear", "variance"}) {
    OdometryConfig c;
    c.noise_form = form;
    const OdometryIncrement truth{0.3, 0.17, -0.1};
    const Eigen::Vector3d want = odometry_noise_stddev(truth, c);
    Rng rng(77);
    const int n = 20000;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) {
      const OdometryIncrement z = sample_odometry(truth, c, rng);
      const Eigen::Vector3d e(z.rot1 - truth.rot1, z.trans - truth.trans, z.rot2 - truth.rot2);
      sum += e;
      sum2 += e.cwiseProduct(e);
    }
    // the sample std-dev's relative standard error is 1/sqrt(2n) = 0.5%, so 3% is 6 of them
    for (int k = 0; k < 3; ++k) {
      const double mean = sum[k] / n;
      const double sd = std::sqrt(sum2[k] / n - mean * mean);
      EXPECT_NEAR(sd / want[k], 1.0, 0.03) << form << " component " << k;
      EXPECT_NEAR(mean, 0.0, 5 * want[k] / std::sqrt(n)) << form << " component " << k;
    }
  }
}

TEST(Robot, FootprintHalfWidthIsTheNearestEdgeFromTheOrigin) {
  RobotConfig square;
  EXPECT_NEAR(square.footprint_half_width(), 0.25, 1e-12);
  EXPECT_NEAR(square.passage_radius(), 0.3, 1e-12);  // 0.25 + 0.1 / 2
  RobotConfig rect;
  rect.footprint = {-0.4, 0.2, 0.3, 0.2, 0.3, -0.2, -0.4, -0.2};  // 0.7 m long, 0.4 m wide
  EXPECT_NEAR(rect.footprint_half_width(), 0.2, 1e-12);
  rect.passage_clearance = 0.2;
  EXPECT_NEAR(rect.passage_radius(), 0.3, 1e-12);
  RobotConfig offset;  // the origin outside the polygon: no half width to speak of
  offset.footprint = {0.1, 0.1, 0.5, 0.1, 0.5, 0.5, 0.1, 0.5};
  EXPECT_EQ(offset.footprint_half_width(), 0.0);
}

TEST(Robot, ConfigValidationCatchesBadValues) {
  RobotConfig ok;
  Validator v1;
  ok.validate(v1);
  EXPECT_TRUE(v1.ok());
  EXPECT_NEAR(ok.footprint_radius(), std::sqrt(0.125), 1e-12);
  ASSERT_EQ(ok.footprint_points().size(), 4u);
  EXPECT_EQ(ok.footprint_points()[1], Eigen::Vector2d(0.25, 0.25));

  RobotConfig bad;
  bad.v_max = 0.0;
  bad.footprint = {0, 0, 1, 1, 2, 2};  // three collinear points
  Validator v2;
  bad.validate(v2);
  ASSERT_EQ(v2.issues().size(), 2u);
  EXPECT_EQ(v2.issues()[0].field, "v_max");
  EXPECT_EQ(v2.issues()[1].field, "footprint");

  RobotConfig odd;
  odd.footprint = {0, 0, 1, 0, 1};
  Validator v3;
  odd.validate(v3);
  EXPECT_FALSE(v3.ok());

  OdometryConfig oc;
  oc.alpha3 = -0.1;
  oc.noise_form = "quadratic";
  Validator v4("odometry");
  oc.validate(v4);
  ASSERT_EQ(v4.issues().size(), 2u);
  EXPECT_EQ(v4.issues()[0].field, "odometry.alpha3");
  EXPECT_EQ(v4.issues()[1].field, "odometry.noise_form");
}

}  // namespace
}  // namespace explora

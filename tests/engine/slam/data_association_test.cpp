#include "slam/data_association.h"

#include <gtest/gtest.h>

#include <limits>

#include "slam/joint_ekf.h"

namespace explora {
namespace {

TEST(DataAssociation, ChiSquareQuantileMatchesTables) {
  EXPECT_NEAR(chi2_quantile(0.95, 3), 7.815, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.99, 3), 11.345, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.99, 2), 9.210, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.999, 3), 16.266, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.95, 1), 3.841, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.025, 3), 0.2158, 1e-4);
  // dof 2 has the closed form -2 ln(1 - p)
  EXPECT_NEAR(chi2_quantile(0.9999, 2), -2.0 * std::log(1e-4), 1e-8);
  // large dof, as the NEES bounds of Monte-Carlo runs need (tables: 124.342 and 67.328 for dof 100)
  EXPECT_NEAR(chi2_quantile(0.975, 100), 129.561, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.025, 100), 74.222, 1e-3);
  EXPECT_NEAR(chi2_cdf(chi2_quantile(0.3, 7), 7), 0.3, 1e-12);
}

TEST(DataAssociation, LogGammaIsStdLgammaWithoutItsGlobalSign) {
  // the chi-square functions run in several trials of a campaign at once: log_gamma must not
  // write std::lgamma's global signgam (ThreadSanitizer saw two campaign jobs race on it)
  EXPECT_NEAR(log_gamma(5.0), std::log(24.0), 1e-13);
  EXPECT_NEAR(log_gamma(0.5), 0.5 * std::log(M_PI), 1e-13);
  EXPECT_NEAR(log_gamma(75.0), std::lgamma(75.0), 1e-10);
  EXPECT_NEAR(log_gamma(-0.5), std::log(2.0 * std::sqrt(M_PI)), 1e-12);  // |Gamma(-1/2)|
}

TEST(DataAssociation, NearestNeighbourPairsEachSideOnce) {
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd d2(3, 3);
  d2 << 1.0, 0.5, inf,  //
      0.2, 4.0, inf,    //
      inf, inf, 20.0;
  const auto m = associate_nearest_neighbour(d2, 11.345);
  // observation 1 takes landmark 0 (0.2), observation 0 then takes landmark 1; 2 is outside the gate
  EXPECT_EQ(m, (std::vector<int>{1, 0, -1}));
}

TEST(DataAssociation, AppearanceNeedsBothTheGateAndTheDescriptor) {
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd d2(3, 3), dd(3, 3);
  d2 << 0.5, 2.0, inf,  //
      1.0, 9.0, inf,    //
      inf, 30.0, 0.1;
  dd << 0.9, 0.1, inf,  //
      0.0, 0.3, inf,    //
      inf, 0.0, 0.7;
  // by descriptor: obs 1 takes landmark 0 (0.0), obs 0 takes landmark 1 (0.1); obs 2's only
  // gated candidate looks different (0.7 >= 0.5) and landmark 1 is outside its gate
  EXPECT_EQ(associate_appearance(d2, dd, 11.345, 0.5, true), (std::vector<int>{1, 0, -1}));
  // by Mahalanobis distance among the look-alikes: obs 0 takes landmark 1 only if 0 is not
  // a candidate; 0 looks different (0.9), so the result is the same
  EXPECT_EQ(associate_appearance(d2, dd, 11.345, 0.5, false), (std::vector<int>{1, 0, -1}));
  // a loose descriptor threshold lets the geometry decide
  EXPECT_EQ(associate_appearance(d2, dd, 11.345, 1.0, false), (std::vector<int>{0, 1, 2}));
}

// a robot whose lateral position is uncertain sees two close, well-known landmarks; its true
// pose is 0.3 m to the right of the estimate, so both observations shift by +0.3 m in y
struct Ambiguity {
  JointEkf<StereoModel> ekf;
  std::vector<StereoObservation> obs;
  explicit Ambiguity(Association a) : ekf(JointEkfOptions{a, 0.99, 0.9999, 1, 100, true}) {
    ekf.initialize({Pose2{0, 0, 0}});
    const Eigen::Matrix3d tiny = 1e-6 * Eigen::Matrix3d::Identity();
    ekf.update(0, {{0, {3.0, 0.0, 0.5}, tiny}, {1, {3.0, 0.4, 0.5}, tiny}});
    ekf.predict(0, Pose2{0, 0, 0}, Eigen::Matrix3d::Identity(), Eigen::Vector3d(1e-4, 0.09, 1e-8).asDiagonal());
    const Eigen::Matrix3d r = 0.0025 * Eigen::Matrix3d::Identity();
    obs = {{0, {3.0, 0.3, 0.5}, r}, {1, {3.0, 0.7, 0.5}, r}};
  }
};

TEST(DataAssociation, NearestNeighbourFindsTheObviousMatch) {
  Ambiguity a(Association::kNearestNeighbour);
  // one observation right on landmark 1 plus the robot's shift is still matched to it
  const Eigen::Matrix3d r = 0.0025 * Eigen::Matrix3d::Identity();
  const auto res = a.ekf.associate(0, {{1, {3.0, 0.4, 0.5}, r}, {7, {1.0, -2.0, 0.5}, r}});
  EXPECT_EQ(res.match, (std::vector<int>{1, -1}));
  EXPECT_TRUE(res.is_new[1]);
}

TEST(DataAssociation, JcbbResolvesAnAmbiguityNearestNeighbourGetsWrong) {
  Ambiguity nn(Association::kNearestNeighbour);
  Ambiguity jcbb(Association::kJcbb);
  // NN pairs each observation with the closest landmark and swaps them
  EXPECT_EQ(nn.ekf.associate(0, nn.obs).match, (std::vector<int>{1, 0}));
  // the joint innovation of the swap is not a common shift, so JCBB rejects it
  EXPECT_EQ(jcbb.ekf.associate(0, jcbb.obs).match, (std::vector<int>{0, 1}));
}

TEST(DataAssociation, JcbbMaximisesPairings) {
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd d2(2, 2);
  d2 << 1.0, 2.0,  //
      1.5, inf;
  // a joint distance that refuses observation 0 with landmark 0 when observation 1 is paired too
  const JointDistance joint = [&](const std::vector<int>& h) {
    if (h[0] == 0 && h[1] == 0) return 1e9;
    double s = 0.0;
    for (int i = 0; i < 2; ++i)
      if (h[i] >= 0) s += d2(i, h[i]);
    return s;
  };
  EXPECT_EQ(associate_jcbb(d2, 11.345, 0.99, 3, joint), (std::vector<int>{1, 0}));
}

}  // namespace
}  // namespace explora

// covariance_problem: what counts as a covariance, and what does not.
#include "slam/covariance_check.h"

#include <gtest/gtest.h>

#include <cmath>

namespace explora {
namespace {

TEST(CovarianceCheck, AcceptsCovariancesZeroAndRoundOff) {
  Eigen::Matrix3d p;
  p << 0.04, 0.01, 0.0, 0.01, 0.09, 0.002, 0.0, 0.002, 0.01;
  EXPECT_EQ(covariance_problem(p), "");
  EXPECT_EQ(covariance_problem(Eigen::Matrix3d::Zero().eval()), "") << "a known pose has no uncertainty";
  // rank one (a perfectly correlated pair) is semi-definite; round-off below it is tolerated
  Eigen::Matrix2d r;
  r << 1.0, 1.0, 1.0, 1.0 - 1e-12;
  EXPECT_EQ(covariance_problem(r), "");
}

TEST(CovarianceCheck, RefusesNonFiniteAsymmetricAndIndefiniteMatrices) {
  Eigen::Matrix3d p = Eigen::Matrix3d::Identity();
  p(2, 2) = std::nan("");
  EXPECT_EQ(covariance_problem(p), "has a non-finite entry");
  p = Eigen::Matrix3d::Identity();
  p(0, 0) = INFINITY;
  EXPECT_EQ(covariance_problem(p), "has a non-finite entry");
  p = Eigen::Matrix3d::Identity();
  p(0, 1) = 0.5;
  EXPECT_EQ(covariance_problem(p), "is not symmetric");
  // positive diagonal, correlation 2: eigenvalues 3, -1 and 1
  p << 1, 2, 0, 2, 1, 0, 0, 0, 1;
  EXPECT_EQ(covariance_problem(p), "is not positive semi-definite (smallest eigenvalue -1, largest entry 2)");
  // a negative variance
  p = Eigen::Matrix3d::Identity() * 0.01;
  p(1, 1) = -1e-6;
  EXPECT_NE(covariance_problem(p).find("not positive semi-definite"), std::string::npos);
}

TEST(CovarianceCheck, WorksOnBlocksOfALargerMatrix) {
  Eigen::MatrixXd big = Eigen::MatrixXd::Identity(9, 9);
  big(4, 3) = big(3, 4) = 3.0;  // the second 3 x 3 block is indefinite, the others fine
  EXPECT_EQ(covariance_problem(big.block<3, 3>(0, 0)), "");
  EXPECT_NE(covariance_problem(big.block<3, 3>(3, 3)), "");
  EXPECT_EQ(covariance_problem(big.block<3, 3>(6, 6)), "");
}

}  // namespace
}  // namespace explora

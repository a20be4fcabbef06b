#include "slam/measurement_model.h"

#include <gtest/gtest.h>

namespace explora {
namespace {

// central differences of f at x, column by column
template <int Rows, int Cols, class F>
Eigen::Matrix<double, Rows, Cols> numeric_jacobian(F f, const Eigen::Matrix<double, Cols, 1>& x) {
  constexpr double h = 1e-6;
  Eigen::Matrix<double, Rows, Cols> j;
  for (int c = 0; c < Cols; ++c) {
    Eigen::Matrix<double, Cols, 1> a = x, b = x;
    a[c] += h;
    b[c] -= h;
    j.col(c) = (f(a) - f(b)) / (2 * h);
  }
  return j;
}

const Eigen::Vector3d kPose(1.2, -0.7, 0.9);

TEST(StereoPointModel, JacobiansMatchNumericalDifferentiation) {
  const Eigen::Vector3d m(3.1, 1.4, 0.6);
  const auto p = StereoPointModel::predict(kPose, m);
  const auto hr = numeric_jacobian<3, 3>([&](const Eigen::Vector3d& x) { return StereoPointModel::predict(x, m).h; }, kPose);
  const auto hm = numeric_jacobian<3, 3>([&](const Eigen::Vector3d& y) { return StereoPointModel::predict(kPose, y).h; }, m);
  EXPECT_LT((p.h_r - hr).norm(), 1e-8);
  EXPECT_LT((p.h_m - hm).norm(), 1e-8);

  const Eigen::Vector3d z(2.0, -0.4, 1.1);
  const auto inv = StereoPointModel::inverse(kPose, z);
  const auto jr = numeric_jacobian<3, 3>([&](const Eigen::Vector3d& x) { return StereoPointModel::inverse(x, z).m; }, kPose);
  const auto jz = numeric_jacobian<3, 3>([&](const Eigen::Vector3d& y) { return StereoPointModel::inverse(kPose, y).m; }, z);
  EXPECT_LT((inv.j_r - jr).norm(), 1e-8);
  EXPECT_LT((inv.j_z - jz).norm(), 1e-8);
  // the landmark height never depends on the heading (the original tool's bug)
  EXPECT_EQ(inv.j_r(2, 2), 0.0);
}

TEST(StereoPointModel, InverseUndoesPrediction) {
  const Eigen::Vector3d m(-2.0, 4.0, 0.3);
  const auto p = StereoPointModel::predict(kPose, m);
  EXPECT_LT((StereoPointModel::inverse(kPose, p.h).m - m).norm(), 1e-12);
  // h_m is a rotation, so its inverse is its transpose (reference 4.1)
  EXPECT_LT((p.h_m * p.h_m.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(RangeBearingModel, JacobiansMatchNumericalDifferentiation) {
  const Eigen::Vector2d m(3.1, 1.4);
  const auto p = RangeBearingModel::predict(kPose, m);
  const auto hr = numeric_jacobian<2, 3>([&](const Eigen::Vector3d& x) { return RangeBearingModel::predict(x, m).h; }, kPose);
  const auto hm = numeric_jacobian<2, 2>([&](const Eigen::Vector2d& y) { return RangeBearingModel::predict(kPose, y).h; }, m);
  EXPECT_LT((p.h_r - hr).norm(), 1e-7);
  EXPECT_LT((p.h_m - hm).norm(), 1e-7);

  const Eigen::Vector2d z(2.5, -0.6);
  const auto inv = RangeBearingModel::inverse(kPose, z);
  const auto jr = numeric_jacobian<2, 3>([&](const Eigen::Vector3d& x) { return RangeBearingModel::inverse(x, z).m; }, kPose);
  const auto jz = numeric_jacobian<2, 2>([&](const Eigen::Vector2d& y) { return RangeBearingModel::inverse(kPose, y).m; }, z);
  EXPECT_LT((inv.j_r - jr).norm(), 1e-7);
  EXPECT_LT((inv.j_z - jz).norm(), 1e-7);
  EXPECT_LT((RangeBearingModel::predict(kPose, inv.m).h - z).norm(), 1e-12);
}

TEST(RangeBearingModel, InnovationWrapsTheBearing) {
  const Eigen::Vector2d nu = RangeBearingModel::innovation({1.0, kPi - 0.05}, {1.0, -kPi + 0.05});
  EXPECT_NEAR(nu.y(), -0.1, 1e-12);
}

}  // namespace
}  // namespace explora

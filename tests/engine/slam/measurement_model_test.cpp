#include "slam/measurement_model.h"

#include <gtest/gtest.h>

#include <cmath>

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

TEST(StereoModel, JacobiansMatchNumericalDifferentiation) {
  const Eigen::Vector3d m(3.1, 1.4, 0.6);
  const auto p = StereoModel{}.predict(kPose, m);
  const auto hr = numeric_jacobian<3, 3>([&](const Eigen::Vector3d& x) { return StereoModel{}.predict(x, m).h; }, kPose);
  const auto hm = numeric_jacobian<3, 3>([&](const Eigen::Vector3d& y) { return StereoModel{}.predict(kPose, y).h; }, m);
  EXPECT_LT((p.h_r - hr).norm(), 1e-8);
  EXPECT_LT((p.h_m - hm).norm(), 1e-8);

  const Eigen::Vector3d z(2.0, -0.4, 1.1);
  const auto inv = StereoModel{}.inverse(kPose, z);
  const auto jr = numeric_jacobian<3, 3>([&](const Eigen::Vector3d& x) { return StereoModel{}.inverse(x, z).m; }, kPose);
  const auto jz = numeric_jacobian<3, 3>([&](const Eigen::Vector3d& y) { return StereoModel{}.inverse(kPose, y).m; }, z);
  EXPECT_LT((inv.j_r - jr).norm(), 1e-8);
  EXPECT_LT((inv.j_z - jz).norm(), 1e-8);
  // the landmark height never depends on the heading (the original tool's bug)
  EXPECT_EQ(inv.j_r(2, 2), 0.0);
}

TEST(StereoModel, InverseUndoesPrediction) {
  const Eigen::Vector3d m(-2.0, 4.0, 0.3);
  const auto p = StereoModel{}.predict(kPose, m);
  EXPECT_LT((StereoModel{}.inverse(kPose, p.h).m - m).norm(), 1e-12);
  // h_m is a rotation, so its inverse is its transpose (reference 4.1)
  EXPECT_LT((p.h_m * p.h_m.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

const StereoModel kPixel(StereoModel::Space::kPixel, CameraConfig{});

TEST(StereoPixelModel, PredictsTheCamerasPixels) {
  // a landmark 3 m ahead of the camera, 0.5 m to its left, 0.2 m above it
  const CameraConfig cam;
  const Eigen::Vector3d camera_point(3.0, 0.5, 0.2);
  const Eigen::Vector3d robot_point = camera_point + Eigen::Vector3d(cam.offset_x, cam.offset_y, cam.offset_z);
  const Eigen::Vector3d pose(1.0, 2.0, 0.3);
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  const Eigen::Vector3d m(pose.x() + c * robot_point.x() - s * robot_point.y(),
                          pose.y() + s * robot_point.x() + c * robot_point.y(), robot_point.z());
  const auto p = kPixel.predict(pose, m);
  EXPECT_TRUE(p.valid);
  EXPECT_LT((p.h - stereo_project(camera_point, cam)).norm(), 1e-9);
  EXPECT_LT((kPixel.inverse(pose, p.h).m - m).norm(), 1e-9);
}

TEST(StereoPixelModel, JacobiansMatchNumericalDifferentiation) {
  const Eigen::Vector3d m(3.1, 1.4, 0.9);
  const auto p = kPixel.predict(kPose, m);
  ASSERT_TRUE(p.valid);
  const auto hr = numeric_jacobian<3, 3>([&](const Eigen::Vector3d& x) { return kPixel.predict(x, m).h; }, kPose);
  const auto hm = numeric_jacobian<3, 3>([&](const Eigen::Vector3d& y) { return kPixel.predict(kPose, y).h; }, m);
  EXPECT_LT((p.h_r - hr).norm(), 1e-5 * hr.norm());
  EXPECT_LT((p.h_m - hm).norm(), 1e-5 * hm.norm());
  const Eigen::Vector3d z(150.0, 110.0, 12.0);
  const auto inv = kPixel.inverse(kPose, z);
  const auto jr = numeric_jacobian<3, 3>([&](const Eigen::Vector3d& x) { return kPixel.inverse(x, z).m; }, kPose);
  const auto jz = numeric_jacobian<3, 3>([&](const Eigen::Vector3d& y) { return kPixel.inverse(kPose, y).m; }, z);
  EXPECT_LT((inv.j_r - jr).norm(), 1e-7);
  EXPECT_LT((inv.j_z - jz).norm(), 1e-7);
  EXPECT_EQ(inv.j_r(2, 2), 0.0);
}

TEST(StereoPixelModel, BehindTheCameraIsNotAPrediction) {
  EXPECT_FALSE(kPixel.predict({0, 0, 0}, {-2.0, 0.0, 1.0}).valid);
  EXPECT_TRUE(kPixel.predict({0, 0, 0}, {2.0, 0.0, 1.0}).valid);
}

TEST(StereoPixelModel, NoiseIsTheTruncatedPixelNoise) {
  const CameraConfig cam;
  // the variance of a normal truncated at 3 sigma is 0.97334 of the untruncated one
  EXPECT_NEAR(kPixel.pixel_covariance(0, 0), 0.97334 * cam.sigma_c * cam.sigma_c, 1e-4);
  EXPECT_NEAR(kPixel.pixel_covariance(2, 2), 0.97334 * cam.sigma_d * cam.sigma_d, 1e-4);
  EXPECT_EQ(kPixel.pixel_covariance(0, 1), 0.0);
  StereoObservation o;
  o.pixel << 1, 2, 3;
  o.point << 4, 5, 6;
  EXPECT_EQ(kPixel.measurement(o), o.pixel);
  EXPECT_EQ(StereoModel{}.measurement(o), o.point);
}

TEST(StereoModel, LinearisedPredictionKeepsTheProjectionAtTheEstimate) {
  // at the linearisation point itself it is the plain prediction
  const Eigen::Vector3d m(3.1, 1.4, 0.9);
  for (const StereoModel& model : {StereoModel{}, kPixel}) {
    const auto a = model.predict(kPose, m);
    const auto b = model.predict_linearised(kPose, m, kPose, m);
    EXPECT_LT((a.h_r - b.h_r).norm() + (a.h_m - b.h_m).norm(), 1e-12);
    // elsewhere: h from the estimate, the robot-frame Jacobian from the first estimate
    const Eigen::Vector3d first(3.3, 1.2, 0.9), lin_pose(1.1, -0.6, 0.85);
    const auto c = model.predict_linearised(kPose, m, lin_pose, first);
    EXPECT_LT((c.h - a.h).norm(), 1e-12);
    EXPECT_GT((c.h_r - a.h_r).norm(), 1e-3);
  }
  // in point space the Jacobians are those of the linearisation point alone
  const auto lin = StereoModel{}.predict(Eigen::Vector3d(1.1, -0.6, 0.85), Eigen::Vector3d(3.3, 1.2, 0.9));
  const auto c = StereoModel{}.predict_linearised(kPose, m, Eigen::Vector3d(1.1, -0.6, 0.85), Eigen::Vector3d(3.3, 1.2, 0.9));
  EXPECT_LT((c.h_r - lin.h_r).norm() + (c.h_m - lin.h_m).norm(), 1e-12);
}

TEST(ObservabilityConstrained, NearestJacobiansThatAnnihilateTheFirstEstimatesUnobservableDirections) {
  const Eigen::Vector3d m(3.1, 1.4, 0.9), first(3.3, 1.2, 0.9), lin_pose(1.1, -0.6, 0.85);
  // the unobservable directions at the linearisation point: x and y translations, rotation about z
  Eigen::Matrix<double, 6, 3> n;
  n << 1, 0, -lin_pose.y(), 0, 1, lin_pose.x(), 0, 0, 1, 1, 0, -first.y(), 0, 1, first.x(), 0, 0, 0;
  const auto plain = kPixel.predict(kPose, m);
  const auto oc = observability_constrained(plain, lin_pose, first);
  Eigen::Matrix<double, 3, 6> h, h_oc, h_fej;
  h << plain.h_r, plain.h_m;
  h_oc << oc.h_r, oc.h_m;
  EXPECT_LT((h_oc * n).norm(), 1e-9);
  EXPECT_GT((h * n).norm(), 1.0);  // the plain Jacobians do not: the estimate moved off the first
  EXPECT_LT((oc.h - plain.h).norm(), 1e-12);
  // nearer the plain Jacobians than the first-estimate ones, which annihilate the same directions
  const auto fej = kPixel.predict_linearised(kPose, m, lin_pose, first);
  h_fej << fej.h_r, fej.h_m;
  EXPECT_LT((h_fej * n).norm(), 1e-9);
  EXPECT_LT((h_oc - h).norm(), (h_fej - h).norm());
  // at its own linearisation point the plain prediction is already constrained
  const auto same = observability_constrained(plain, kPose, m);
  EXPECT_LT((same.h_r - plain.h_r).norm() + (same.h_m - plain.h_m).norm(), 1e-9);

  // the 2D range-bearing model the same way
  const Eigen::Vector2d m2(3.1, 1.4), first2(3.3, 1.2);
  const auto rb = observability_constrained(RangeBearingModel::predict(kPose, m2), lin_pose, first2);
  Eigen::Matrix<double, 5, 3> n2;
  n2 << 1, 0, -lin_pose.y(), 0, 1, lin_pose.x(), 0, 0, 1, 1, 0, -first2.y(), 0, 1, first2.x();
  Eigen::Matrix<double, 2, 5> h2;
  h2 << rb.h_r, rb.h_m;
  EXPECT_LT((h2 * n2).norm(), 1e-9);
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

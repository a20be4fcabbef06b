#include "explora/stereo_camera.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "explora/scenario.h"
#include "explora/world.h"
#include "support/worlds.h"

namespace explora {
namespace {

using testing::box_scenario;

// world position of a point given in the camera frame of a robot at `pose`
Eigen::Vector3d camera_to_world(const Pose2& pose, const CameraConfig& c, const Eigen::Vector3d& cam) {
  const Eigen::Vector2d xy = pose.transform({cam.x() + c.offset_x, cam.y() + c.offset_y});
  return {xy.x(), xy.y(), cam.z() + c.offset_z};
}

TEST(StereoCamera, ProjectAndBackProjectRoundTrip) {
  const CameraConfig c;
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(2.0, 0.3, -0.2), Eigen::Vector3d(4.5, -1.0, 0.5),
                                  Eigen::Vector3d(0.7, 0.0, 0.0)}) {
    const Eigen::Vector3d crd = stereo_project(p, c);
    EXPECT_NEAR((stereo_back_project(crd, c) - p).norm(), 0.0, 1e-12);
  }
  // the optical axis lands on the principal point, with disparity f I / X
  const Eigen::Vector3d centre = stereo_project({2.0, 0.0, 0.0}, c);
  EXPECT_DOUBLE_EQ(centre.x(), 160.0);
  EXPECT_DOUBLE_EQ(centre.y(), 120.0);
  EXPECT_DOUBLE_EQ(centre.z(), 15.0);
  // a point to the left has a smaller column, a point above a larger row
  EXPECT_LT(stereo_project({2.0, 0.5, 0.0}, c).x(), 160.0);
  EXPECT_GT(stereo_project({2.0, 0.0, 0.5}, c).y(), 120.0);
}

TEST(StereoCamera, DepthStddevGrowsWithDepthSquared) {
  const CameraConfig c;
  // reference 1.4: sigma_X = X^2 sigma_d / (f I) = 4 / 30 = 0.133 m at 2 m
  const Eigen::Matrix3d cov2 = stereo_covariance(stereo_project({2.0, 0.0, 0.0}, c), c);
  EXPECT_NEAR(std::sqrt(cov2(0, 0)), 4.0 / 30.0, 1e-12);
  EXPECT_NEAR(std::sqrt(cov2(0, 0)), 0.133, 5e-4);
  const Eigen::Matrix3d cov1 = stereo_covariance(stereo_project({1.0, 0.0, 0.0}, c), c);
  EXPECT_NEAR(std::sqrt(cov1(0, 0)), 1.0 / 30.0, 1e-12);
  // on the axis the lateral std-dev is X sigma_c / f
  EXPECT_NEAR(std::sqrt(cov2(1, 1)), 2.0 * 3.3 / 300.0, 1e-12);
  EXPECT_NEAR(cov2(0, 1), 0.0, 1e-15);
  // symmetric, positive definite off the axis too
  const Eigen::Matrix3d cov = stereo_covariance(stereo_project({3.0, 0.8, 0.3}, c), c);
  EXPECT_NEAR((cov - cov.transpose()).norm(), 0.0, 1e-15);
  EXPECT_GT(cov.determinant(), 0.0);
}

TEST(StereoCamera, NoiselessObservationIsTheLandmarkInTheRobotFrame) {
  Scenario s = box_scenario(20.0, 20.0);
  CameraConfig c;
  c.sigma_c = c.sigma_r = c.sigma_d = 0.0;
  const Pose2 pose{8.0, 9.0, 0.7};
  s.landmarks.push_back({42, camera_to_world(pose, c, {3.0, 0.4, 0.1})});
  const World world(s, 0.1, 0.5);
  Rng rng(1);
  std::vector<StereoObservation> obs;
  simulate_stereo(world, pose, c, rng, obs);
  ASSERT_EQ(obs.size(), 1u);
  EXPECT_EQ(obs[0].landmark_id, 42);
  const Eigen::Vector2d local = pose.inverse_transform(s.landmarks[0].position.head<2>());
  EXPECT_NEAR(obs[0].point.x(), local.x(), 1e-9);
  EXPECT_NEAR(obs[0].point.y(), local.y(), 1e-9);
  EXPECT_NEAR(obs[0].point.z(), s.landmarks[0].position.z(), 1e-9);
  // the robot-frame point is the camera point plus the offset
  EXPECT_NEAR(obs[0].point.x(), 3.0 + c.offset_x, 1e-9);
}

TEST(StereoCamera, RejectsOutsideFieldOfViewRangeAndBehindWalls) {
  Scenario s = box_scenario(20.0, 20.0);
  CameraConfig c;
  const Pose2 pose{5.0, 10.0, 0.0};
  auto at = [&](double range, double bearing_deg, double z) {
    const double b = bearing_deg * kPi / 180;
    return camera_to_world(pose, c, {range * std::cos(b), range * std::sin(b), z});
  };
  // ids: even are visible, odd are not
  s.landmarks = {
      {0, at(3.0, 25.0, 0.0)},   // inside the 28.07 deg half-angle
      {1, at(3.0, 30.0, 0.0)},   // outside it
      {2, at(4.9, -5.0, 0.0)},   // inside the 5 m range
      {3, at(5.1, 5.0, 0.0)},    // beyond it
      {5, at(3.0, 180.0, 0.0)},  // behind the camera
      {7, at(2.0, 0.0, 0.9)},    // 24 deg above the axis, beyond the 21.8 deg half-angle
      {4, at(2.0, 0.0, 0.7)},    // 19 deg above, inside
  };
  // a wall across the view at 1.5 m ahead on the right side hides landmark 9; landmark 6 sits on
  // a wall and the occlusion margin lets it be seen
  const Eigen::Vector3d hidden = at(3.0, -15.0, 0.0);
  s.landmarks.push_back({9, hidden});
  const Eigen::Vector3d cam = camera_to_world(pose, c, Eigen::Vector3d::Zero());
  s.walls.push_back({{cam.x() + 1.5, cam.y() - 2.0}, {cam.x() + 1.5, cam.y() - 0.3}});
  const Eigen::Vector3d on_wall = at(4.0, 12.0, 0.0);
  s.walls.push_back({{on_wall.x(), on_wall.y() - 0.5}, {on_wall.x(), on_wall.y() + 0.5}});
  s.landmarks.push_back({6, on_wall});
  const World world(s, 0.1, 0.5);
  Rng rng(2);
  std::vector<StereoObservation> obs;
  simulate_stereo(world, pose, c, rng, obs);
  std::vector<int> ids;
  for (const auto& o : obs) ids.push_back(o.landmark_id);
  EXPECT_EQ(ids, (std::vector<int>{0, 2, 4, 6}));
  EXPECT_EQ(count_visible_landmarks(world, pose, c), 4);
  // with no occlusion margin the wall under landmark 6 hides it
  c.occlusion_margin = 0.0;
  EXPECT_EQ(count_visible_landmarks(world, pose, c), 3);
}

TEST(StereoCamera, ObservationsComeSortedById) {
  Scenario s = box_scenario(20.0, 20.0);
  const CameraConfig c;
  const Pose2 pose{5.0, 10.0, 0.0};
  for (int i = 0; i < 6; ++i) s.landmarks.push_back({100 - 7 * i, camera_to_world(pose, c, {1.0 + 0.5 * i, 0.1 * (i - 3), 0.0})});
  const World world(s, 0.1, 0.5);
  Rng rng(3);
  std::vector<StereoObservation> obs;
  simulate_stereo(world, pose, c, rng, obs);
  ASSERT_EQ(obs.size(), 6u);
  for (std::size_t i = 1; i < obs.size(); ++i) EXPECT_LT(obs[i - 1].landmark_id, obs[i].landmark_id);
}

TEST(StereoCamera, EmpiricalCovarianceMatchesTheJacobianCovariance) {
  Scenario s = box_scenario(20.0, 20.0);
  CameraConfig c;
  c.truncate_sigmas = 6.0;  // keep truncation from shrinking the variance (by 2.7% at 3 sigma)
  const Pose2 pose{5.0, 10.0, 0.4};
  const Eigen::Vector3d cam_point(2.0, 0.3, 0.2);
  s.landmarks.push_back({0, camera_to_world(pose, c, cam_point)});
  const World world(s, 0.1, 0.5);
  Rng rng(4);
  std::vector<StereoObservation> obs;
  const int n = 20000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum2 = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    simulate_stereo(world, pose, c, rng, obs);
    ASSERT_EQ(obs.size(), 1u);
    sum += obs[0].point;
    sum2 += obs[0].point * obs[0].point.transpose();
  }
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Matrix3d emp = sum2 / n - mean * mean.transpose();
  const Eigen::Matrix3d want = stereo_covariance(stereo_project(cam_point, c), c);
  // the sample variance's relative error is ~1% at n = 20000; the rest of the 10% allows for
  // the curvature of 1/d (second order, about 3% at d = 15 +- 1 px)
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(emp(k, k) / want(k, k), 1.0, 0.10) << k;
  // correlations agree too
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      EXPECT_NEAR(emp(i, j) / std::sqrt(emp(i, i) * emp(j, j)), want(i, j) / std::sqrt(want(i, i) * want(j, j)), 0.05);
}

TEST(StereoCamera, ValidationRejectsBadValues) {
  CameraConfig c;
  c.focal_px = 0.0;
  c.truncate_sigmas = 0.0;
  Validator v("camera");
  c.validate(v);
  ASSERT_EQ(v.issues().size(), 2u);
  EXPECT_EQ(v.issues()[0].field, "camera.focal_px");
  EXPECT_EQ(v.issues()[1].field, "camera.truncate_sigmas");
}

}  // namespace
}  // namespace explora

// The stereo camera (reference 1.4): pinhole projection to (column, row, disparity), visibility
// tests, truncated pixel noise, back-projection and its first-order covariance.
#include "explora/stereo_camera.h"

#include <algorithm>
#include <cmath>

#include "explora/scenario.h"
#include "explora/world.h"

namespace explora {
namespace {

// The landmark in the camera frame when the camera sees it, per the rules of reference 1.4.
bool visible_in_camera(const World& world, const Pose2& robot_pose, const Eigen::Vector2d& camera_xy,
                       const Landmark& landmark, const CameraConfig& config, Eigen::Vector3d& camera_point) {
  const Eigen::Vector2d local = robot_pose.inverse_transform(landmark.position.head<2>());
  const double x = local.x() - config.offset_x;
  const double y = local.y() - config.offset_y;
  const double z = landmark.position.z() - config.offset_z;
  if (x <= 0.0) return false;
  const double horizontal = std::hypot(x, y);
  if (horizontal < config.range_min || horizontal >= config.range_max) return false;
  const double cx = 0.5 * config.width_px, cy = 0.5 * config.height_px;
  if (std::abs(std::atan2(y, x)) > std::atan(cx / config.focal_px)) return false;
  if (std::abs(std::atan2(z, x)) > std::atan(cy / config.focal_px)) return false;
  camera_point = {x, y, z};
  const Eigen::Vector3d crd = stereo_project(camera_point, config);
  if (crd.x() < 0.0 || crd.x() > config.width_px || crd.y() < 0.0 || crd.y() > config.height_px) return false;
  // landmarks sit on walls, so hits within the margin of the landmark do not occlude it
  return world.line_of_sight(camera_xy, landmark.position.head<2>(), config.occlusion_margin);
}

}  // namespace

void CameraConfig::validate(Validator& check) const {
  check.gt("focal_px", focal_px, 0.0);
  check.gt("baseline", baseline, 0.0);
  check.gt("width_px", width_px, 0);
  check.gt("height_px", height_px, 0);
  check.ge("range_min", range_min, 0.0);
  check.gt("range_max", range_max, range_min);
  check.ge("sigma_c", sigma_c, 0.0);
  check.ge("sigma_r", sigma_r, 0.0);
  check.ge("sigma_d", sigma_d, 0.0);
  check.gt("truncate_sigmas", truncate_sigmas, 0.0);
  check.ge("occlusion_margin", occlusion_margin, 0.0);
}

Eigen::Vector3d stereo_project(const Eigen::Vector3d& p, const CameraConfig& config) {
  const double f = config.focal_px, cx = 0.5 * config.width_px, cy = 0.5 * config.height_px;
  return {-f * p.y() / p.x() + cx, f * p.z() / p.x() + cy, f * config.baseline / p.x()};
}

Eigen::Vector3d stereo_back_project(const Eigen::Vector3d& crd, const CameraConfig& config) {
  const double f = config.focal_px, b = config.baseline;
  const double cx = 0.5 * config.width_px, cy = 0.5 * config.height_px;
  const double d = crd.z();
  return {f * b / d, b * (cx - crd.x()) / d, b * (crd.y() - cy) / d};
}

Eigen::Matrix3d stereo_back_projection_jacobian(const Eigen::Vector3d& crd, const CameraConfig& config) {
  const double f = config.focal_px, b = config.baseline;
  const double cx = 0.5 * config.width_px, cy = 0.5 * config.height_px;
  const double c = crd.x(), r = crd.y(), d = crd.z();
  Eigen::Matrix3d j;
  j << 0.0, 0.0, -f * b / (d * d),
      -b / d, 0.0, -b * (cx - c) / (d * d),
      0.0, b / d, -b * (r - cy) / (d * d);
  return j;
}

Eigen::Matrix3d stereo_covariance(const Eigen::Vector3d& crd, const CameraConfig& config) {
  const Eigen::Matrix3d j = stereo_back_projection_jacobian(crd, config);
  const Eigen::Vector3d var(config.sigma_c * config.sigma_c, config.sigma_r * config.sigma_r,
                            config.sigma_d * config.sigma_d);
  return j * var.asDiagonal() * j.transpose();
}

Eigen::Matrix3d stereo_pixel_covariance(const CameraConfig& config) {
  // variance of N(0, 1) truncated at +-k: 1 - 2 k phi(k) / (2 Phi(k) - 1)
  const double k = config.truncate_sigmas;
  const double phi = std::exp(-0.5 * k * k) / std::sqrt(2.0 * M_PI);
  const double mass = std::erf(k / std::sqrt(2.0));
  const double ratio = 1.0 - 2.0 * k * phi / mass;
  return Eigen::Vector3d(config.sigma_c * config.sigma_c, config.sigma_r * config.sigma_r,
                         config.sigma_d * config.sigma_d).asDiagonal() * ratio;
}

void simulate_stereo(const World& world, const Pose2& robot_pose, const CameraConfig& config, Rng& rng,
                     std::vector<StereoObservation>& out, const StereoAppearance& appearance) {
  out.clear();
  thread_local std::vector<int> candidates;
  const Eigen::Vector2d camera_xy = robot_pose.transform({config.offset_x, config.offset_y});
  world.landmarks_near(camera_xy, config.range_max, candidates);
  const Eigen::Vector3d offset(config.offset_x, config.offset_y, config.offset_z);
  for (const int i : candidates) {
    const Landmark& landmark = world.landmarks()[i];
    Eigen::Vector3d camera_point;
    if (!visible_in_camera(world, robot_pose, camera_xy, landmark, config, camera_point)) continue;
    Eigen::Vector3d crd = stereo_project(camera_point, config);
    crd.x() += rng.truncated_normal(0.0, config.sigma_c, config.truncate_sigmas);
    crd.y() += rng.truncated_normal(0.0, config.sigma_r, config.truncate_sigmas);
    crd.z() += rng.truncated_normal(0.0, config.sigma_d, config.truncate_sigmas);
    // a far landmark with large disparity noise could leave no positive disparity to invert
    if (crd.z() <= 1e-9) continue;
    StereoObservation obs;
    obs.landmark_id = landmark.id;
    // camera axes are the robot's, so only the offset separates the two frames
    obs.point = stereo_back_project(crd, config) + offset;
    obs.covariance = stereo_covariance(crd, config);
    obs.pixel = crd;
    if (appearance.descriptors) {
      obs.descriptor = (*appearance.descriptors)[i];
      // a stream of its own, so the pixel noise is the same with or without descriptors
      if (appearance.noise > 0.0)
        for (int k = 0; k < obs.descriptor.size(); ++k) obs.descriptor[k] += appearance.rng->normal(0.0, appearance.noise);
    }
    out.push_back(obs);
  }
  std::sort(out.begin(), out.end(),
            [](const StereoObservation& a, const StereoObservation& b) { return a.landmark_id < b.landmark_id; });
}

int count_visible_landmarks(const World& world, const Pose2& robot_pose, const CameraConfig& config) {
  thread_local std::vector<int> candidates;
  const Eigen::Vector2d camera_xy = robot_pose.transform({config.offset_x, config.offset_y});
  world.landmarks_near(camera_xy, config.range_max, candidates);
  int seen = 0;
  Eigen::Vector3d camera_point;
  for (const int i : candidates)
    seen += visible_in_camera(world, robot_pose, camera_xy, world.landmarks()[i], config, camera_point);
  return seen;
}

}  // namespace explora

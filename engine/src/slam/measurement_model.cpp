#include "slam/measurement_model.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace explora {

namespace {

// the robot-frame point (u, v, w) of landmark m and its Jacobians w.r.t. the pose and m
void robot_frame_point(const Eigen::Vector3d& pose, const Eigen::Vector3d& m, Eigen::Vector3d& p, Eigen::Matrix3d& h_r,
                       Eigen::Matrix3d& h_m) {
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  const double dx = m.x() - pose.x(), dy = m.y() - pose.y();
  p << c * dx + s * dy, -s * dx + c * dy, m.z();
  h_r << -c, -s, p.y(),
      s, -c, -p.x(),
      0.0, 0.0, 0.0;
  h_m << c, s, 0.0,
      -s, c, 0.0,
      0.0, 0.0, 1.0;
}

// nearer than this in front of the camera a point has no usable projection
constexpr double kMinDepth = 0.05;  // m

}  // namespace

StereoModel::StereoModel(Space space_in, const CameraConfig& camera_in)
    : space(space_in), camera(camera_in), pixel_covariance(stereo_pixel_covariance(camera_in)) {}

StereoModel stereo_model(const std::string& measurement_space, const CameraConfig& camera) {
  return StereoModel(measurement_space == "point" ? StereoModel::Space::kPoint : StereoModel::Space::kPixel, camera);
}

StereoModel::Prediction StereoModel::project(const Eigen::Vector3d& pose, const LandmarkVector& m,
                                             const Eigen::Matrix3d& point_h_r, const Eigen::Matrix3d& point_h_m) const {
  Eigen::Vector3d p;
  Eigen::Matrix3d unused_r, unused_m;
  robot_frame_point(pose, m, p, unused_r, unused_m);
  Prediction out;
  if (space == Space::kPoint) {
    out.h = p;
    out.h_r = point_h_r;
    out.h_m = point_h_m;
    return out;
  }
  const double f = camera.focal_px, b = camera.baseline;
  const double x = p.x() - camera.offset_x, y = p.y() - camera.offset_y, z = p.z() - camera.offset_z;
  out.valid = x > kMinDepth;
  const double xs = std::max(x, kMinDepth);  // keeps h finite where it is not valid
  out.h = stereo_project({xs, y, z}, camera);
  Eigen::Matrix3d j;  // d(c, r, d)/d(camera point)
  j << f * y / (xs * xs), -f / xs, 0.0,
      -f * z / (xs * xs), 0.0, f / xs,
      -f * b / (xs * xs), 0.0, 0.0;
  out.h_r = j * point_h_r;
  out.h_m = j * point_h_m;
  return out;
}

StereoModel::Prediction StereoModel::predict(const Eigen::Vector3d& pose, const LandmarkVector& m) const {
  Eigen::Vector3d p;
  Eigen::Matrix3d h_r, h_m;
  robot_frame_point(pose, m, p, h_r, h_m);
  return project(pose, m, h_r, h_m);
}

StereoModel::Prediction StereoModel::predict_linearised(const Eigen::Vector3d& pose, const LandmarkVector& m,
                                                        const Eigen::Vector3d& pose_lin, const LandmarkVector& m_lin) const {
  Eigen::Vector3d p;
  Eigen::Matrix3d h_r, h_m;
  robot_frame_point(pose_lin, m_lin, p, h_r, h_m);
  return project(pose, m, h_r, h_m);
}

StereoModel::Inverse StereoModel::inverse(const Eigen::Vector3d& pose, const Measurement& z) const {
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  Eigen::Vector3d q = z;  // the robot-frame point
  Eigen::Matrix3d dq = Eigen::Matrix3d::Identity();
  if (space == Space::kPixel) {
    q = stereo_back_project(z, camera) + Eigen::Vector3d(camera.offset_x, camera.offset_y, camera.offset_z);
    dq = stereo_back_projection_jacobian(z, camera);
  }
  const double u = q.x(), v = q.y();
  Inverse inv;
  inv.m << pose.x() + c * u - s * v, pose.y() + s * u + c * v, q.z();
  // the height does not depend on the heading (the original tool's J(2,2) = 1 was a bug)
  inv.j_r << 1.0, 0.0, -s * u - c * v,
      0.0, 1.0, c * u - s * v,
      0.0, 0.0, 0.0;
  Eigen::Matrix3d rot;
  rot << c, -s, 0.0,
      s, c, 0.0,
      0.0, 0.0, 1.0;
  inv.j_z = rot * dq;
  return inv;
}

RangeBearingModel::Prediction RangeBearingModel::predict(const Eigen::Vector3d& pose, const LandmarkVector& m) {
  const double dx = m.x() - pose.x(), dy = m.y() - pose.y();
  const double q = dx * dx + dy * dy, r = std::sqrt(q);
  Prediction p;
  p.h << r, wrap_angle(std::atan2(dy, dx) - pose.z());
  p.h_r << -dx / r, -dy / r, 0.0,
      dy / q, -dx / q, -1.0;
  p.h_m << dx / r, dy / r,
      -dy / q, dx / q;
  return p;
}

RangeBearingModel::Prediction RangeBearingModel::predict_linearised(const Eigen::Vector3d& pose, const LandmarkVector& m,
                                                                    const Eigen::Vector3d& pose_lin,
                                                                    const LandmarkVector& m_lin) {
  Prediction p = predict(pose_lin, m_lin);
  p.h = predict(pose, m).h;
  return p;
}

RangeBearingModel::Inverse RangeBearingModel::inverse(const Eigen::Vector3d& pose, const Measurement& z) {
  const double a = pose.z() + z.y();
  const double c = std::cos(a), s = std::sin(a), r = z.x();
  Inverse inv;
  inv.m << pose.x() + r * c, pose.y() + r * s;
  inv.j_r << 1.0, 0.0, -r * s,
      0.0, 1.0, r * c;
  inv.j_z << c, -r * s,
      s, r * c;
  return inv;
}

}  // namespace explora

#include "slam/measurement_model.h"

#include <cmath>

namespace explora {

StereoPointModel::Prediction StereoPointModel::predict(const Eigen::Vector3d& pose, const LandmarkVector& m) {
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  const double dx = m.x() - pose.x(), dy = m.y() - pose.y();
  Prediction p;
  p.h << c * dx + s * dy, -s * dx + c * dy, m.z();
  p.h_r << -c, -s, -s * dx + c * dy,
      s, -c, -c * dx - s * dy,
      0.0, 0.0, 0.0;
  p.h_m << c, s, 0.0,
      -s, c, 0.0,
      0.0, 0.0, 1.0;
  return p;
}

StereoPointModel::Inverse StereoPointModel::inverse(const Eigen::Vector3d& pose, const Measurement& z) {
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  const double u = z.x(), v = z.y();
  Inverse inv;
  inv.m << pose.x() + c * u - s * v, pose.y() + s * u + c * v, z.z();
  // the height does not depend on the heading (the original tool's J(2,2) = 1 was a bug)
  inv.j_r << 1.0, 0.0, -s * u - c * v,
      0.0, 1.0, c * u - s * v,
      0.0, 0.0, 0.0;
  inv.j_z << c, -s, 0.0,
      s, c, 0.0,
      0.0, 0.0, 1.0;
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

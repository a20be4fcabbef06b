// Robot body and motion: unicycle kinematics, footprint, and the rot1-trans-rot2 odometry model.
#include "explora/robot.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace explora {

void RobotConfig::validate(Validator& check) const {
  check.gt("v_max", v_max, 0.0);
  check.gt("w_max", w_max, 0.0);
  const bool shape_ok = footprint.size() >= 6 && footprint.size() % 2 == 0;
  check.require(shape_ok, "footprint", Validator::str(footprint.size()) + " values",
                "must hold an even number (>= 6) of values: x1 y1 x2 y2 x3 y3 ...");
  if (!shape_ok) return;
  // shoelace area; a degenerate polygon cannot collide with anything
  double area2 = 0.0;
  const std::size_t n = footprint.size() / 2;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++)
    area2 += footprint[2 * j] * footprint[2 * i + 1] - footprint[2 * i] * footprint[2 * j + 1];
  check.require(std::abs(area2) > 1e-9, "footprint", Validator::str(std::abs(area2) / 2) + " m^2",
                "must enclose a non-zero area");
  check.ge("passage_clearance", passage_clearance, 0.0);
}

std::vector<Eigen::Vector2d> RobotConfig::footprint_points() const {
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(footprint.size() / 2);
  for (std::size_t i = 0; i + 1 < footprint.size(); i += 2) pts.emplace_back(footprint[i], footprint[i + 1]);
  return pts;
}

double RobotConfig::footprint_radius() const {
  double r = 0.0;
  for (std::size_t i = 0; i + 1 < footprint.size(); i += 2) r = std::max(r, std::hypot(footprint[i], footprint[i + 1]));
  return r;
}

double RobotConfig::footprint_half_width() const {
  const std::vector<Eigen::Vector2d> pts = footprint_points();
  const int n = static_cast<int>(pts.size());
  if (n < 3 || !point_in_polygon(Eigen::Vector2d::Zero(), pts)) return 0.0;
  double nearest = std::numeric_limits<double>::infinity();
  for (int i = 0, j = n - 1; i < n; j = i++)
    nearest = std::min(nearest, point_segment_distance(Eigen::Vector2d::Zero(), Segment{pts[j], pts[i]}));
  return nearest;
}

void OdometryConfig::validate(Validator& check) const {
  check.ge("alpha1", alpha1, 0.0);
  check.ge("alpha2", alpha2, 0.0);
  check.ge("alpha3", alpha3, 0.0);
  check.ge("alpha4", alpha4, 0.0);
  check.one_of("noise_form", noise_form, {"std-linear", "variance"});
  check.one_of("reverse", reverse, {"negative", "turn"});
}

Pose2 unicycle_step(const Pose2& pose, double v, double w, double dt) {
  const double mid = pose.theta + 0.5 * w * dt;
  return {pose.x + v * dt * std::cos(mid), pose.y + v * dt * std::sin(mid), wrap_angle(pose.theta + w * dt)};
}

OdometryIncrement odometry_increment(const Pose2& from, const Pose2& to, bool negative_reverse) {
  const double dx = to.x - from.x, dy = to.y - from.y;
  OdometryIncrement inc;
  inc.trans = std::hypot(dx, dy);
  if (inc.trans < 1e-9) {
    // no translation: the heading of the motion is undefined, so rot1 carries all the turn
    inc.rot1 = wrap_angle(to.theta - from.theta);
    inc.rot2 = 0.0;
  } else {
    inc.rot1 = wrap_angle(std::atan2(dy, dx) - from.theta);
    if (negative_reverse && std::abs(inc.rot1) > 0.5 * M_PI) {
      // backwards: the same displacement as a negative translation along the flipped direction
      inc.trans = -inc.trans;
      inc.rot1 = wrap_angle(inc.rot1 + M_PI);
    }
    inc.rot2 = wrap_angle(to.theta - from.theta - inc.rot1);
  }
  return inc;
}

Pose2 apply_increment(const Pose2& pose, const OdometryIncrement& inc) {
  const double h = pose.theta + inc.rot1;
  return {pose.x + inc.trans * std::cos(h), pose.y + inc.trans * std::sin(h), wrap_angle(h + inc.rot2)};
}

Eigen::Vector3d odometry_noise_stddev(const OdometryIncrement& inc, const OdometryConfig& c) {
  const double r1 = std::abs(inc.rot1), r2 = std::abs(inc.rot2), t = std::abs(inc.trans);
  if (c.noise_form == "variance") {
    // Thrun, Probabilistic Robotics table 5.6: variances quadratic in the motion
    return {std::sqrt(c.alpha1 * r1 * r1 + c.alpha2 * t * t),
            std::sqrt(c.alpha3 * t * t + c.alpha4 * (r1 * r1 + r2 * r2)),
            std::sqrt(c.alpha1 * r2 * r2 + c.alpha2 * t * t)};
  }
  // std-linear (reference 1.3): standard deviations linear in the motion
  return {c.alpha1 * r1 + c.alpha2 * t, c.alpha3 * t + c.alpha4 * std::abs(inc.rot1 + inc.rot2),
          c.alpha1 * r2 + c.alpha2 * t};
}

OdometryIncrement sample_odometry(const OdometryIncrement& truth, const OdometryConfig& config, Rng& rng) {
  const Eigen::Vector3d sd = odometry_noise_stddev(truth, config);
  OdometryIncrement out;
  out.rot1 = truth.rot1 + rng.normal(0.0, sd.x());
  out.trans = truth.trans + rng.normal(0.0, sd.y());
  out.rot2 = truth.rot2 + rng.normal(0.0, sd.z());
  return out;
}

}  // namespace explora

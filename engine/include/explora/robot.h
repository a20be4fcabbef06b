// The robot body: unicycle kinematics with speed limits, a polygon footprint, and odometry.
#pragma once

#include <vector>

#include "explora/geometry.h"
#include "explora/rng.h"
#include "explora/validator.h"

namespace explora {

/// Body and speed limits of every robot of the team.
struct RobotConfig {
  double v_max = 0.35;  // m/s, largest forward speed; typically 0.35
  double w_max = 0.25;  // rad/s, largest turn rate; typically 0.25
  // m, footprint polygon in the robot frame as x1 y1 x2 y2 ...; typically a 0.5 m square
  std::vector<double> footprint = {-0.25, 0.25, 0.25, 0.25, 0.25, -0.25, -0.25, -0.25};
  // m, how much wider than the footprint a door or corridor must be for the robot to pass it
  // (a robot's centre keeps half of it beyond the footprint's half width from every wall);
  // typically 0.1
  double passage_clearance = 0.1;

  template <class V> void visit(V& v) {
    v.field("v_max", v_max, "m/s", "largest forward speed");
    v.field("w_max", w_max, "rad/s", "largest turn rate");
    v.field("footprint", footprint, "m", "footprint polygon in the robot frame, x1 y1 x2 y2 ...");
    v.field("passage_clearance", passage_clearance, "m",
            "how much wider than the footprint a door must be for the robot to pass it");
  }
  void validate(Validator& check) const;
  /// The footprint as points (validate() first).
  std::vector<Eigen::Vector2d> footprint_points() const;
  /// Radius of the circle around the robot origin that holds the footprint.
  double footprint_radius() const;
  /// Half the footprint's width: the distance from the robot origin to the nearest footprint
  /// edge (0 when the origin is outside the polygon). 0.25 m for the default square.
  double footprint_half_width() const;
  /// The clearance from every wall that the robot's centre keeps where it can pass:
  /// footprint_half_width() + passage_clearance / 2 (0.3 m by default: doors of 0.6 m and more).
  double passage_radius() const { return footprint_half_width() + 0.5 * passage_clearance; }
};

/// Odometry noise of the rot1-trans-rot2 model (Thrun, Probabilistic Robotics 5.4).
struct OdometryConfig {
  double alpha1 = 0.04;  // rotation noise per rotation; typically 0.04
  double alpha2 = 0.04;  // rotation noise per translation (rad/m in std-linear form); typically 0.04
  double alpha3 = 0.04;  // translation noise per translation; typically 0.04
  double alpha4 = 0.04;  // translation noise per rotation (m/rad in std-linear form); typically 0.04
  // "std-linear": standard deviations linear in the motion (the original tool);
  // "variance": Thrun's table, variances alpha1*rot^2 + alpha2*trans^2
  std::string noise_form = "std-linear";
  // a motion against the heading (the bumper's back-off): "negative" reads it as a negative
  // translation, so its rotations stay small; "turn" as rot1 = pi and rot2 = -pi (noise
  // alpha1 pi, 0.13 rad a step at 0.04); typically negative
  std::string reverse = "negative";

  template <class V> void visit(V& v) {
    v.field("alpha1", alpha1, "1", "rotation noise from rotation");
    v.field("alpha2", alpha2, "rad/m", "rotation noise from translation");
    v.field("alpha3", alpha3, "1", "translation noise from translation");
    v.field("alpha4", alpha4, "m/rad", "translation noise from rotation");
    v.field("noise_form", noise_form, "", "std-linear (original tool) or variance (Thrun)");
    v.field("reverse", reverse, "", "a motion against the heading: negative translation, or a half turn (turn)");
  }
  void validate(Validator& check) const;
};

/// A motion increment in the rot1-trans-rot2 decomposition.
struct OdometryIncrement {
  double rot1 = 0.0;   // rad
  double trans = 0.0;  // m
  double rot2 = 0.0;   // rad
};

/// One step of unicycle motion with mid-point heading: x += v dt cos(theta + w dt / 2), ...
Pose2 unicycle_step(const Pose2& pose, double v, double w, double dt);

/// The exact increment that takes `from` to `to`. With `negative_reverse`, a motion against the
/// heading has a negative translation (and small rotations) instead of rot1 = pi.
OdometryIncrement odometry_increment(const Pose2& from, const Pose2& to, bool negative_reverse = false);

/// Applies an increment to a pose.
Pose2 apply_increment(const Pose2& pose, const OdometryIncrement& inc);

/// Standard deviations (rot1, trans, rot2) of the increment's noise under the configured form.
Eigen::Vector3d odometry_noise_stddev(const OdometryIncrement& inc, const OdometryConfig& config);

/// A noisy odometry reading of the true increment (what the robot's encoders report).
OdometryIncrement sample_odometry(const OdometryIncrement& truth, const OdometryConfig& config, Rng& rng);

}  // namespace explora

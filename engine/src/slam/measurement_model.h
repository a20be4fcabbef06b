// Landmark measurement models for the joint EKF (reference 4.1). A model gives, for a planar robot
// pose x_r = (x, y, theta) and a landmark m, the predicted measurement h and its Jacobians
// H_r = dh/dx_r and H_m = dh/dm, the inverse model m = g(x_r, z) with J_r = dg/dx_r and
// J_z = dg/dz, and the innovation z - h (which wraps angles where the model has them). The filter
// is a template over the model, so both models share every line of the filter code.
#pragma once

#include <Eigen/Core>

#include "explora/geometry.h"
#include "explora/stereo_camera.h"

namespace explora {

/// A range-bearing measurement of a 2D landmark in the robot frame (the UTIAS MRCLAM kind).
struct RangeBearingObservation {
  int landmark_id = -1;  // identity (barcode), for known association and metrics
  double range = 0.0;    // m
  double bearing = 0.0;  // rad, counter-clockwise from the robot's heading
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();  // (range, bearing)
};

/// A 3D point in the robot frame (x forward, y left, z up; the stereo camera's offset already
/// added back), landmark = 3D world point. k = d = 3.
struct StereoPointModel {
  static constexpr int kMeasurement = 3;  // k
  static constexpr int kLandmark = 3;     // d
  using Observation = StereoObservation;
  using Measurement = Eigen::Vector3d;
  using MeasurementCovariance = Eigen::Matrix3d;
  using LandmarkVector = Eigen::Vector3d;

  struct Prediction {
    Measurement h;
    Eigen::Matrix<double, 3, 3> h_r;  // dh/dx_r
    Eigen::Matrix<double, 3, 3> h_m;  // dh/dm
  };
  struct Inverse {
    LandmarkVector m;
    Eigen::Matrix<double, 3, 3> j_r;  // dm/dx_r
    Eigen::Matrix<double, 3, 3> j_z;  // dm/dz
  };

  static Prediction predict(const Eigen::Vector3d& pose, const LandmarkVector& m);
  static Inverse inverse(const Eigen::Vector3d& pose, const Measurement& z);
  static Measurement innovation(const Measurement& z, const Measurement& h) { return z - h; }

  static int landmark_id(const Observation& o) { return o.landmark_id; }
  static Measurement measurement(const Observation& o) { return o.point; }
  static MeasurementCovariance covariance(const Observation& o) { return o.covariance; }
  /// The landmark as a 3D point (for the team estimate).
  static Eigen::Vector3d to_point(const LandmarkVector& m) { return m; }
  static Eigen::Matrix3d to_point_covariance(const Eigen::Matrix3d& c) { return c; }
};

/// Range and bearing of a 2D landmark from the robot centre; landmark = world (x, y). k = d = 2.
struct RangeBearingModel {
  static constexpr int kMeasurement = 2;
  static constexpr int kLandmark = 2;
  using Observation = RangeBearingObservation;
  using Measurement = Eigen::Vector2d;  // (range, bearing)
  using MeasurementCovariance = Eigen::Matrix2d;
  using LandmarkVector = Eigen::Vector2d;

  struct Prediction {
    Measurement h;
    Eigen::Matrix<double, 2, 3> h_r;
    Eigen::Matrix<double, 2, 2> h_m;
  };
  struct Inverse {
    LandmarkVector m;
    Eigen::Matrix<double, 2, 3> j_r;
    Eigen::Matrix<double, 2, 2> j_z;
  };

  static Prediction predict(const Eigen::Vector3d& pose, const LandmarkVector& m);
  static Inverse inverse(const Eigen::Vector3d& pose, const Measurement& z);
  static Measurement innovation(const Measurement& z, const Measurement& h) {
    return {z.x() - h.x(), wrap_angle(z.y() - h.y())};
  }

  static int landmark_id(const Observation& o) { return o.landmark_id; }
  static Measurement measurement(const Observation& o) { return {o.range, o.bearing}; }
  static MeasurementCovariance covariance(const Observation& o) { return o.covariance; }
  /// The landmark on the floor (z = 0), with zero height variance.
  static Eigen::Vector3d to_point(const LandmarkVector& m) { return {m.x(), m.y(), 0.0}; }
  static Eigen::Matrix3d to_point_covariance(const Eigen::Matrix2d& c) {
    Eigen::Matrix3d out = Eigen::Matrix3d::Zero();
    out.topLeftCorner<2, 2>() = c;
    return out;
  }
};

}  // namespace explora

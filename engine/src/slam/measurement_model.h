// Landmark measurement models for the joint EKF and the particle filter (reference 4.1). A model
// is a value the filter holds (it may carry sensor parameters); it gives, for a planar robot
// pose x_r = (x, y, theta) and a landmark m, the predicted measurement h and its Jacobians
// H_r = dh/dx_r and H_m = dh/dm, the inverse model m = g(x_r, z) with J_r = dg/dx_r and
// J_z = dg/dz, and the innovation z - h (which wraps angles where the model has them). The filter
// is a template over the model, so both models share every line of the filter code.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <string>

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

/// A stereo landmark: a 3D world point. Two measurement spaces (k = d = 3):
///  - kPoint: the back-projected 3D point in the robot frame (x forward, y left, z up; the
///    camera's offset added back) with the covariance the camera linearised at the noisy pixels
///    (the original tool's filter, reference 4.1);
///  - kPixel: the (column, row, disparity) pixels themselves with the pixel noise the camera
///    draws, so the noise is the Gaussian the simulator adds and the depth's nonlinearity is
///    linearised at the estimate rather than at the noisy measurement (reference 4.1, end).
/// A default-constructed model is the point model.
struct StereoModel {
  static constexpr int kMeasurement = 3;  // k
  static constexpr int kLandmark = 3;     // d
  static constexpr bool kAlwaysPredictable = false;  // a point behind the camera has no pixels
  using Observation = StereoObservation;
  using Measurement = Eigen::Vector3d;
  using MeasurementCovariance = Eigen::Matrix3d;
  using LandmarkVector = Eigen::Vector3d;
  enum class Space { kPoint, kPixel };

  StereoModel() = default;
  /// The pixel noise is that of the camera's draws: the variance of a normal truncated at
  /// camera.truncate_sigmas.
  StereoModel(Space space, const CameraConfig& camera);

  struct Prediction {
    Measurement h;
    Eigen::Matrix<double, 3, 3> h_r;  // dh/dx_r
    Eigen::Matrix<double, 3, 3> h_m;  // dh/dm
    bool valid = true;                // false when the point lies behind the camera (pixel space)
  };
  struct Inverse {
    LandmarkVector m;
    Eigen::Matrix<double, 3, 3> j_r;  // dm/dx_r
    Eigen::Matrix<double, 3, 3> j_z;  // dm/dz
  };

  Prediction predict(const Eigen::Vector3d& pose, const LandmarkVector& m) const;
  /// h at (pose, m), the Jacobians of the robot-frame point at the linearisation point
  /// (pose_lin, m_lin) (first-estimate Jacobians, Huang, Mourikis and Roumeliotis 2008), times the
  /// projection's Jacobian at (pose, m), which leaves the observability of the heading alone.
  Prediction predict_linearised(const Eigen::Vector3d& pose, const LandmarkVector& m, const Eigen::Vector3d& pose_lin,
                                const LandmarkVector& m_lin) const;
  Inverse inverse(const Eigen::Vector3d& pose, const Measurement& z) const;
  /// Whether z has a point: pixels need a positive disparity.
  bool invertible(const Measurement& z) const { return space == Space::kPoint || z.z() > 0.0; }
  static Measurement innovation(const Measurement& z, const Measurement& h) { return z - h; }

  static int landmark_id(const Observation& o) { return o.landmark_id; }
  static const Descriptor* descriptor(const Observation& o) { return o.descriptor.size() ? &o.descriptor : nullptr; }
  /// How far ahead the observed point lies (m): its back-projected forward distance.
  static double depth(const Observation& o) { return o.point.x(); }
  Measurement measurement(const Observation& o) const { return space == Space::kPixel ? o.pixel : o.point; }
  MeasurementCovariance covariance(const Observation& o) const {
    return space == Space::kPixel ? pixel_covariance : o.covariance;
  }
  /// The landmark as a 3D point (for the team estimate).
  static Eigen::Vector3d to_point(const LandmarkVector& m) { return m; }
  static Eigen::Matrix3d to_point_covariance(const Eigen::Matrix3d& c) { return c; }

  Space space = Space::kPoint;
  CameraConfig camera;
  Eigen::Matrix3d pixel_covariance = Eigen::Matrix3d::Identity();

 private:
  Prediction project(const Eigen::Vector3d& pose, const LandmarkVector& m, const Eigen::Matrix3d& point_h_r,
                     const Eigen::Matrix3d& point_h_m) const;
};

/// The stereo model of a configured measurement space ("pixel" or "point", validated) and camera.
StereoModel stereo_model(const std::string& measurement_space, const CameraConfig& camera);

/// Range and bearing of a 2D landmark from the robot centre; landmark = world (x, y). k = d = 2.
struct RangeBearingModel {
  static constexpr int kMeasurement = 2;
  static constexpr int kLandmark = 2;
  static constexpr bool kAlwaysPredictable = true;
  using Observation = RangeBearingObservation;
  using Measurement = Eigen::Vector2d;  // (range, bearing)
  using MeasurementCovariance = Eigen::Matrix2d;
  using LandmarkVector = Eigen::Vector2d;

  struct Prediction {
    Measurement h;
    Eigen::Matrix<double, 2, 3> h_r;
    Eigen::Matrix<double, 2, 2> h_m;
    bool valid = true;
  };
  struct Inverse {
    LandmarkVector m;
    Eigen::Matrix<double, 2, 3> j_r;
    Eigen::Matrix<double, 2, 2> j_z;
  };

  static Prediction predict(const Eigen::Vector3d& pose, const LandmarkVector& m);
  /// h at (pose, m), both Jacobians at (pose_lin, m_lin) (first-estimate Jacobians)
  static Prediction predict_linearised(const Eigen::Vector3d& pose, const LandmarkVector& m,
                                       const Eigen::Vector3d& pose_lin, const LandmarkVector& m_lin);
  static Inverse inverse(const Eigen::Vector3d& pose, const Measurement& z);
  /// Whether z has a point: a positive range.
  static bool invertible(const Measurement& z) { return z.x() > 0.0; }
  static Measurement innovation(const Measurement& z, const Measurement& h) {
    return {z.x() - h.x(), wrap_angle(z.y() - h.y())};
  }

  static int landmark_id(const Observation& o) { return o.landmark_id; }
  static const Descriptor* descriptor(const Observation&) { return nullptr; }  // barcodes are ids
  static double depth(const Observation& o) { return o.range; }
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

/// The observability-constrained Jacobians (Huang, Mourikis and Roumeliotis 2010) of a robot-landmark
/// prediction of either model: [H_r H_m] moved to the nearest matrix (Frobenius norm) that
/// annihilates the unobservable directions of planar SLAM at the linearisation point (pose_lin,
/// m_lin): the two global translations and the rotation about the vertical,
/// H* = H - H N (N^T N)^-1 N^T. h is left alone.
template <class Prediction, class LandmarkVector>
Prediction observability_constrained(Prediction pred, const Eigen::Vector3d& pose_lin, const LandmarkVector& m_lin) {
  constexpr int k = decltype(pred.h_m)::RowsAtCompileTime, d = decltype(pred.h_m)::ColsAtCompileTime;
  Eigen::Matrix<double, 3 + d, 3> n = Eigen::Matrix<double, 3 + d, 3>::Zero();
  n.template block<3, 3>(0, 0) << 1.0, 0.0, -pose_lin.y(), 0.0, 1.0, pose_lin.x(), 0.0, 0.0, 1.0;
  n.template block<2, 3>(3, 0) << 1.0, 0.0, -m_lin.y(), 0.0, 1.0, m_lin.x();
  Eigen::Matrix<double, k, 3 + d> h;
  h << pred.h_r, pred.h_m;
  const Eigen::Matrix3d gram = n.transpose() * n;
  h -= (h * n) * gram.ldlt().solve(n.transpose());
  pred.h_r = h.template leftCols<3>();
  pred.h_m = h.template rightCols<d>();
  return pred;
}

}  // namespace explora

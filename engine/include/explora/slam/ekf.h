// Configuration of the joint EKF back end `ekf`, registered with it as slam.ekf.*
// (SlamRegistration::settings).
#pragma once

#include <string>

#include "explora/validator.h"

namespace explora {

/// The joint EKF back end `ekf`.
struct EkfConfig {
  // appearance (descriptor and chi-square gate, the original tool's) | known (true ids) | nn
  // (nearest neighbour) | jcbb; typically appearance
  std::string association = "appearance";
  double descriptor_threshold = 0.5;     // appearance: descriptor distance under which landmarks may match; typically 0.5
  std::string nearest_by = "descriptor"; // appearance: descriptor | mahalanobis, the candidate taken; typically descriptor
  double gate_quantile = 0.99;           // chi-square quantile of the matching gate; typically 0.99
  double new_landmark_quantile = 0.9999; // chi-square quantile beyond which an observation is a new landmark; typically 0.9999
  int confirm_after = 1;                 // count, sightings before a landmark is exported; typically 1 (off)
  int max_landmarks = 1000;              // count, landmarks the state holds at most; typically 1000
  bool joseph = true;                    // Joseph-form covariance update; typically true
  std::string measurement_space = "pixel";  // pixel (column, row, disparity) | point (back-projected 3D point); typically pixel
  bool first_estimate_jacobians = true;  // Jacobians at each landmark's first estimate (FEJ-EKF); typically true
  bool observability_constrained = false; // measurement Jacobians at the estimate, constrained to FEJ's nullspace (OC-EKF); typically false
  int update_iterations = 1;             // count, Gauss-Newton iterations of each update (iterated EKF; 1 = plain); typically 1
  int update_steps = 1;                  // count, recursive update (Zanetti 2012): each update in this many relinearised fractions; typically 1
  double recursive_heading_sd = 0.0;     // rad, the recursive update only above this prior heading deviation (0 = always); typically 0.05
  double new_landmark_max_depth = 5.0;   // m, observations measured deeper start no landmark (0 = no limit); typically 5, the camera's range
  std::string landmark_init = "unscented";  // unscented (sigma points over the measurement noise) | linear (at the noisy measurement); typically unscented

  template <class V> void visit(V& v) {
    v.field("association", association, "", "data association: appearance, known, nn or jcbb");
    v.field("descriptor_threshold", descriptor_threshold, "1",
            "appearance: descriptor distance under which a landmark may match");
    v.field("nearest_by", nearest_by, "", "appearance: take the candidate nearest by descriptor or by mahalanobis distance");
    v.field("gate_quantile", gate_quantile, "1", "chi-square quantile of the matching gate");
    v.field("new_landmark_quantile", new_landmark_quantile, "1",
            "chi-square quantile beyond which an unmatched observation starts a landmark");
    v.field("confirm_after", confirm_after, "count", "sightings before a landmark is exported (1 = at once)");
    v.field("max_landmarks", max_landmarks, "count", "landmarks the state holds at most");
    v.field("joseph", joseph, "", "Joseph-form covariance update");
    v.field("measurement_space", measurement_space, "",
            "filter the stereo pixels (pixel) or the back-projected 3D point (point, the original tool's)");
    v.field("first_estimate_jacobians", first_estimate_jacobians, "",
            "Jacobians at each landmark's first estimate and each robot's propagated pose (FEJ-EKF)");
    v.field("observability_constrained", observability_constrained, "",
            "measurement Jacobians at the current estimate, projected to annihilate the unobservable directions "
            "of the first estimates (OC-EKF; needs first_estimate_jacobians)");
    v.field("update_iterations", update_iterations, "count",
            "Gauss-Newton iterations of each update, h and the projection relinearised at the posterior (1 = the plain EKF)");
    v.field("update_steps", update_steps, "count",
            "recursive update filter (Zanetti 2012): each update applied in this many fractions, h and the "
            "projection's Jacobian re-evaluated before each (1 = the plain EKF)");
    v.field("recursive_heading_sd", recursive_heading_sd, "rad",
            "update_steps apply only when the updating robot's prior heading standard deviation exceeds this (0 = always)");
    v.field("new_landmark_max_depth", new_landmark_max_depth, "m",
            "observations measured deeper than this start no landmark (0 = no limit)");
    v.field("landmark_init", landmark_init, "",
            "a new landmark's mean and covariance: unscented (sigma points of the measurement noise through the "
            "inverse model) or linear (linearised at the noisy measurement, the original tool's)");
  }
  void validate(Validator& check) const;
};

}  // namespace explora

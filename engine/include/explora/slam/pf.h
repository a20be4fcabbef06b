// Configuration of the particle-filter back end `pf`, registered with it as slam.pf.*
// (SlamRegistration::settings).
#pragma once

#include <string>

#include "explora/validator.h"

namespace explora {

/// The particle-filter back end `pf` (FastSLAM 1.0 or 2.0, reference 4.3). Its random stream
/// is StreamKind::kSlam of the trial seed.
struct PfConfig {
  int particles = 100;                    // count, for the whole team; typically 100
  std::string proposal = "fastslam2";     // fastslam1 (odometry) | fastslam2 (measurement-informed); typically fastslam2
  double resample_threshold = 0.5;        // 1, resample when ESS < this * particles; typically 0.5
  std::string association = "ml";         // known (true ids) | ml (maximum likelihood in a gate); typically ml
  double gate_quantile = 0.99;            // chi-square quantile of the matching gate; typically 0.99
  double new_landmark_quantile = 0.9999;  // chi-square quantile beyond which an observation is a new landmark; typically 0.9999
  std::string estimate = "mean";          // mean (weighted cloud) | best (highest cumulative likelihood); typically mean
  std::string measurement_space = "pixel";  // pixel (column, row, disparity) | point (back-projected 3D point); typically pixel
  double proposal_inflation = 1.0;  // 1, factor on the motion noise covariance the proposal draws from; typically 1
  double roughening = 0.0;          // 1, jitter after resampling, in standard deviations of the cloud (x, y, theta); typically 0

  template <class V> void visit(V& v) {
    v.field("particles", particles, "count", "particles for the whole team");
    v.field("proposal", proposal, "", "fastslam1 (odometry proposal) or fastslam2 (measurement-informed)");
    v.field("resample_threshold", resample_threshold, "1", "resample when the effective sample size < this * particles");
    v.field("association", association, "", "data association per particle: known or ml");
    v.field("gate_quantile", gate_quantile, "1", "chi-square quantile of the matching gate");
    v.field("new_landmark_quantile", new_landmark_quantile, "1",
            "chi-square quantile beyond which an unmatched observation starts a landmark");
    v.field("estimate", estimate, "", "team estimate: mean (weighted cloud) or best particle");
    v.field("measurement_space", measurement_space, "",
            "weigh and update by the stereo pixels (pixel) or the back-projected 3D point (point)");
    v.field("proposal_inflation", proposal_inflation, "1", "factor on the motion noise covariance of the proposal");
    v.field("roughening", roughening, "1", "jitter added to each pose after resampling, in cloud standard deviations");
  }
  void validate(Validator& check) const;
};

}  // namespace explora

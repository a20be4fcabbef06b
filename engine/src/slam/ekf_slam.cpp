#include "slam/ekf_slam.h"

#include <cassert>
#include <fmt/format.h>

#include "explora/config.h"
#include "explora/error.h"
#include "slam/data_association.h"

namespace explora {

void EkfConfig::validate(Validator& check) const {
  check.one_of("association", association, {"appearance", "known", "nn", "jcbb"});
  check.gt("descriptor_threshold", descriptor_threshold, 0.0);
  check.one_of("nearest_by", nearest_by, {"descriptor", "mahalanobis"});
  validate_association_quantiles(check, gate_quantile, new_landmark_quantile);
  check.ge("confirm_after", confirm_after, 1);
  check.ge("max_landmarks", max_landmarks, 1);
  check.one_of("measurement_space", measurement_space, {"pixel", "point"});
  check.in_range("update_iterations", update_iterations, 1, 50);
  check.in_range("update_steps", update_steps, 1, 50);
  check.ge("recursive_heading_sd", recursive_heading_sd, 0.0);
  check.require(update_steps == 1 || update_iterations == 1, "update_steps", Validator::str(update_steps),
                "must be 1 when update_iterations is above 1 (the recursive and the iterated update are alternatives)");
  check.ge("new_landmark_max_depth", new_landmark_max_depth, 0.0);
  check.one_of("landmark_init", landmark_init, {"unscented", "linear"});
  // the OC-EKF's motion and augmentation Jacobians are the first estimates'
  check.require(!observability_constrained || first_estimate_jacobians, "observability_constrained", "true",
                "needs first_estimate_jacobians=true");
}

JointEkfOptions ekf_options(const EkfConfig& config) {
  JointEkfOptions o;
  o.association = config.association == "known" ? Association::kKnown
                  : config.association == "jcbb" ? Association::kJcbb
                  : config.association == "nn"   ? Association::kNearestNeighbour
                                                 : Association::kAppearance;
  o.descriptor_threshold = config.descriptor_threshold;
  o.nearest_by = config.nearest_by == "mahalanobis" ? NearestBy::kMahalanobis : NearestBy::kDescriptor;
  o.gate_quantile = config.gate_quantile;
  o.new_landmark_quantile = config.new_landmark_quantile;
  o.confirm_after = config.confirm_after;
  o.max_landmarks = config.max_landmarks;
  o.joseph = config.joseph;
  o.first_estimate_jacobians = config.first_estimate_jacobians;
  o.observability_constrained = config.observability_constrained;
  o.update_iterations = config.update_iterations;
  o.update_steps = config.update_steps;
  o.recursive_heading_sd = config.recursive_heading_sd;
  if (config.new_landmark_max_depth > 0.0) o.max_new_depth = config.new_landmark_max_depth;
  o.unscented_landmark_init = config.landmark_init == "unscented";
  return o;
}

SlamStepStats step_stats(const EkfUpdateStats& u) {
  SlamStepStats s;
  s.matched = u.matched;
  s.new_landmarks = u.new_landmarks;
  s.rejected = u.rejected;
  s.nis = u.nis;
  s.nis_dof = u.nis_dof;
  s.true_matches = u.true_matches;
  s.false_matches = u.false_matches;
  s.missed_matches = u.missed_matches;
  s.duplicates = u.duplicates;
  s.capacity_rejected = u.capacity_rejected;
  return s;
}

EkfSlam::EkfSlam(const EkfConfig& config, const OdometryConfig& odometry, const CameraConfig& camera)
    : odometry_(odometry), filter_(ekf_options(config), stereo_model(config.measurement_space, camera)) {}

void EkfSlam::initialize(const std::vector<Pose2>& start_poses) {
  filter_.initialize(start_poses);
  stats_ = {};
  export_estimate();
}

void EkfSlam::step(const SlamStepInput& input) {
  const int robots = filter_.robots();
  assert(static_cast<int>(input.odometry.size()) == robots);
  for (int r = 0; r < robots; ++r) filter_.predict(r, input.odometry[r], odometry_);
  EkfUpdateStats total;
  estimate_.observed_landmarks.resize(robots);
  for (int r = 0; r < robots; ++r) {
    estimate_.observed_landmarks[r].clear();
    if (r >= static_cast<int>(input.observations.size())) continue;
    total += filter_.update(r, input.observations[r]);
    estimate_.observed_landmarks[r] = filter_.last_update_landmarks();
  }
  if (const std::string problem = filter_.health_problem(); !problem.empty())
    throw TrialFailure(input.step, "ekf: " + problem);
  stats_ = step_stats(total);
  export_estimate();
}

void EkfSlam::export_estimate() {
  const int robots = filter_.robots();
  estimate_.poses.resize(robots);
  estimate_.pose_covariances.resize(robots);
  for (int r = 0; r < robots; ++r) {
    estimate_.poses[r] = filter_.pose(r);
    estimate_.pose_covariances[r] = filter_.pose_covariance(r);
  }
  estimate_.landmarks.clear();
  for (int i = 0; i < filter_.landmarks(); ++i) {
    // tentative landmarks stay in the filter but out of the map
    if (!filter_.landmark_confirmed(i)) continue;
    estimate_.landmarks.push_back({i, filter_.landmark_true_id(i), filter_.landmark(i), filter_.landmark_covariance(i)});
  }
}

SlamRegistration ekf_registration() {
  return {"ekf", "joint EKF over the team's poses and one shared landmark map (appearance, known, nn or jcbb association)",
          [](const TrialConfig& config) { return std::make_unique<EkfSlam>(config.slam.settings<EkfConfig>(), config.odometry, config.camera); },
          [](const TrialConfig& config, double /*scenario_landmarks*/) {
            // the state grows to 3 per robot plus 3 per landmark, max_landmarks at most; the
            // covariance is copied once when its capacity doubles
            const double n = 3.0 * config.robots + 3.0 * config.slam.settings<EkfConfig>().max_landmarks;
            return SlamMemory{2 * n * n * 8,
                              fmt::format("ekf covariance of {:.0f} x {:.0f} (max_landmarks {}, copied once as it grows)",
                                          n, n, config.slam.settings<EkfConfig>().max_landmarks)};
          },
          "ekf",
          std::make_shared<SettingsOf<EkfConfig>>()};
}

}  // namespace explora

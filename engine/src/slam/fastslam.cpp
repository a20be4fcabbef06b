#include "slam/fastslam.h"

#include <cassert>
#include <fmt/format.h>

#include "explora/config.h"
#include "explora/error.h"
#include "slam/data_association.h"
#include "explora/rng.h"

namespace explora {

void PfConfig::validate(Validator& check) const {
  check.ge("particles", particles, 1);
  check.one_of("proposal", proposal, {"fastslam1", "fastslam2"});
  check.require(resample_threshold >= 0.0 && resample_threshold <= 1.0, "resample_threshold",
                Validator::str(resample_threshold), "must be in [0, 1]");
  check.one_of("association", association, {"known", "ml"});
  validate_association_quantiles(check, gate_quantile, new_landmark_quantile);
  check.one_of("estimate", estimate, {"mean", "best"});
  check.one_of("measurement_space", measurement_space, {"pixel", "point"});
  check.ge("proposal_inflation", proposal_inflation, 1.0);
  check.ge("roughening", roughening, 0.0);
}

FastSlamOptions fastslam_options(const PfConfig& config) {
  FastSlamOptions o;
  o.particles = config.particles;
  o.proposal = config.proposal == "fastslam1" ? PfProposal::kFastSlam1 : PfProposal::kFastSlam2;
  o.resample_threshold = config.resample_threshold;
  o.association = config.association == "known" ? PfAssociation::kKnown : PfAssociation::kMaximumLikelihood;
  o.gate_quantile = config.gate_quantile;
  o.new_landmark_quantile = config.new_landmark_quantile;
  o.estimate = config.estimate == "best" ? PfEstimate::kBest : PfEstimate::kMean;
  o.proposal_inflation = config.proposal_inflation;
  o.roughening = config.roughening;
  return o;
}

PfSlam::PfSlam(const PfConfig& config, const OdometryConfig& odometry, const CameraConfig& camera, std::uint64_t seed)
    : odometry_(odometry),
      filter_(fastslam_options(config), Rng::stream(seed, StreamKind::kSlam, 0).next_u64(),
              stereo_model(config.measurement_space, camera)) {}

void PfSlam::initialize(const std::vector<Pose2>& start_poses) {
  filter_.initialize(start_poses);
  stats_ = {};
  export_estimate();
}

void PfSlam::step(const SlamStepInput& input) {
  const int robots = filter_.robots();
  assert(static_cast<int>(input.odometry.size()) == robots);
  for (int r = 0; r < robots; ++r) filter_.predict(r, input.odometry[r], odometry_);
  SlamStepStats total;
  static const std::vector<StereoObservation> kNone;
  for (int r = 0; r < robots; ++r) {
    // a robot without observations still draws its motion
    const SlamStepStats s = filter_.update(r, r < static_cast<int>(input.observations.size()) ? input.observations[r] : kNone);
    total.matched += s.matched;
    total.new_landmarks += s.new_landmarks;
    total.rejected += s.rejected;
    total.nis += s.nis;
    total.nis_dof += s.nis_dof;
  }
  if (const std::string problem = filter_.health_problem(); !problem.empty())
    throw TrialFailure(input.step, "pf: " + problem);
  filter_.resample_if_needed();
  stats_ = total;
  export_estimate();
}

void PfSlam::export_estimate() {
  const int robots = filter_.robots();
  estimate_.poses.resize(robots);
  estimate_.pose_covariances.resize(robots);
  for (int r = 0; r < robots; ++r) {
    estimate_.poses[r] = filter_.pose(r);
    estimate_.pose_covariances[r] = filter_.pose_covariance(r);
  }
  filter_.landmark_estimates(estimate_.landmarks);
}

SlamRegistration pf_registration() {
  return {"pf", "FastSLAM 1.0 or 2.0 particle filter over the team's poses, one landmark map per particle (known or ml)",
          [](const TrialConfig& config) {
            return std::make_unique<PfSlam>(config.slam.settings<PfConfig>(), config.odometry, config.camera, config.seed);
          },
          [](const TrialConfig& config, double scenario_landmarks) {
            // every particle may end up with a private copy of every landmark (copy-on-write after
            // resampling), twice while resampling; a landmark: id, 3D mean, 3 x 3 covariance,
            // sightings, map overhead
            constexpr double kLandmarkBytes = 8 + 3 * 8 + 9 * 8 + 8 + 16;
            const double particles = config.slam.settings<PfConfig>().particles;
            return SlamMemory{2 * particles * (config.robots * 12 * 8 + scenario_landmarks * kLandmarkBytes),
                              fmt::format("pf maps of {:.0f} particles x {:.0f} landmarks", particles, scenario_landmarks)};
          },
          "pf",
          std::make_shared<SettingsOf<PfConfig>>()};
}

}  // namespace explora

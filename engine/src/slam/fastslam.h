// The `pf` back end: FastSLAM 1.0 or 2.0 over the whole team (reference 4.3) on the stereo
// point landmarks, one particle filter for every robot at once (particle_filter.h).
#pragma once

#include <cstdint>

#include "explora/robot.h"
#include "explora/slam.h"
#include "explora/slam/pf.h"
#include "slam/particle_filter.h"

namespace explora {

/// The filter options of a PfConfig (its strings already validated).
FastSlamOptions fastslam_options(const PfConfig& config);

class PfSlam final : public SlamBackend {
 public:
  /// `seed` is the trial seed; the filter draws from its StreamKind::kSlam stream.
  PfSlam(const PfConfig& config, const OdometryConfig& odometry, const CameraConfig& camera, std::uint64_t seed);
  std::string name() const override { return "pf"; }
  void initialize(const std::vector<Pose2>& start_poses) override;
  /// Predicts every robot from its odometry, updates robot by robot, then resamples when the
  /// effective sample size is low; throws TrialFailure when the weights degenerate.
  void step(const SlamStepInput& input) override;
  const TeamEstimate& estimate() const override { return estimate_; }
  SlamStepStats last_step_stats() const override { return stats_; }

  const FastSlam<StereoModel>& filter() const { return filter_; }

 private:
  void export_estimate();

  OdometryConfig odometry_;
  FastSlam<StereoModel> filter_;
  TeamEstimate estimate_;
  SlamStepStats stats_;
};

SlamRegistration pf_registration();

}  // namespace explora

// The `ekf` back end: one joint EKF over the whole team and one shared map of 3D point landmarks
// seen by the stereo cameras (reference 4.1, 4.2).
#pragma once

#include "explora/robot.h"
#include "explora/slam.h"
#include "explora/slam/ekf.h"
#include "slam/joint_ekf.h"

namespace explora {

/// The filter options of an EkfConfig (its association string already validated).
JointEkfOptions ekf_options(const EkfConfig& config);
/// The step stats a back end reports for a filter update's.
SlamStepStats step_stats(const EkfUpdateStats& update);

class EkfSlam final : public SlamBackend {
 public:
  EkfSlam(const EkfConfig& config, const OdometryConfig& odometry, const CameraConfig& camera);
  std::string name() const override { return "ekf"; }
  void initialize(const std::vector<Pose2>& start_poses) override;
  /// Predicts every robot from its odometry, then updates robot by robot; throws TrialFailure when
  /// the filter turns numerically unhealthy.
  void step(const SlamStepInput& input) override;
  const TeamEstimate& estimate() const override { return estimate_; }
  SlamStepStats last_step_stats() const override { return stats_; }
  bool reports_observed_landmarks() const override { return true; }

  const JointEkf<StereoModel>& filter() const { return filter_; }

 private:
  void export_estimate();

  OdometryConfig odometry_;
  JointEkf<StereoModel> filter_;
  TeamEstimate estimate_;
  SlamStepStats stats_;
};

SlamRegistration ekf_registration();

}  // namespace explora

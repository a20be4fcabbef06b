// The `none` back end: the team "estimate" is the true pose, with zero covariance and no map.
// It is the oracle baseline for exploration-only comparisons.
#pragma once

#include "explora/slam.h"

namespace explora {

class GroundTruthSlam final : public SlamBackend {
 public:
  std::string name() const override { return "none"; }
  void initialize(const std::vector<Pose2>& start_poses) override;
  void step(const SlamStepInput& input) override;
  const TeamEstimate& estimate() const override { return estimate_; }

 private:
  TeamEstimate estimate_;
};

SlamRegistration ground_truth_registration();

}  // namespace explora

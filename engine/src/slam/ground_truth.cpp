#include "slam/ground_truth.h"

#include <cassert>

namespace explora {

void GroundTruthSlam::initialize(const std::vector<Pose2>& start_poses) {
  estimate_.poses = start_poses;
  estimate_.pose_covariances.assign(start_poses.size(), Eigen::Matrix3d::Zero());
  estimate_.landmarks.clear();
}

void GroundTruthSlam::step(const SlamStepInput& input) {
  assert(input.oracle_poses && input.oracle_poses->size() == estimate_.poses.size());
  estimate_.poses = *input.oracle_poses;
}

SlamRegistration ground_truth_registration() {
  return {"none", "ground-truth pose, no landmark map (exploration-only baseline)",
          [](const TrialConfig&) { return std::make_unique<GroundTruthSlam>(); },
          [](const TrialConfig&, double) { return SlamMemory{0.0, "no SLAM state"}; }};
}

}  // namespace explora

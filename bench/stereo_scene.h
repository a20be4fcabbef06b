// The scene of the SLAM step benchmarks (ekf_bench, pf_bench): M landmarks on arcs in front of
// a team of N robots, every camera seeing every landmark, and the observations a camera would
// report of them (pixels, their back-projected point and its covariance), without noise.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "explora/geometry.h"
#include "explora/slam.h"
#include "explora/stereo_camera.h"

namespace explora::bench {

class StereoScene {
 public:
  StereoScene(int landmarks, int robots, const CameraConfig& camera) : camera_(camera), robots_(robots) {
    for (int r = 0; r < robots; ++r) truth_.push_back({-0.3 * r, 0.1 * r, 0.05 * r});
    for (int i = 0; i < landmarks; ++i) {
      // arcs of 100 within +-0.5 rad of the x axis, 1 m apart (3 to 12 m away), so that every
      // camera sees every landmark and they stay apart for the association
      const double a = -0.5 + 1.0 * (i % 100) / 99.0, radius = 3.0 + 1.0 * (i / 100);
      landmarks_.emplace_back(radius * std::cos(a), radius * std::sin(a), 0.3 + 0.01 * (i % 7));
    }
  }

  const std::vector<Pose2>& truth() const { return truth_; }

  /// The first step: no motion, robot 0 sees every landmark (so that all are mapped).
  SlamStepInput first_step() {
    SlamStepInput in = step({});
    for (int i = 0; i < static_cast<int>(landmarks_.size()); ++i) in.observations[0].push_back(observe(0, i));
    return in;
  }

  /// Every robot turns on the spot by 0.01 rad (back and forth, so the landmarks stay in view),
  /// then sees the landmarks `seen`.
  SlamStepInput step(const std::vector<int>& seen) {
    SlamStepInput in;
    in.step = ++step_;
    const double turn = step_ == 1 ? 0.0 : step_ % 2 ? 0.01 : -0.01;
    in.odometry.assign(robots_, OdometryIncrement{turn, 0.0, 0.0});
    in.observations.resize(robots_);
    for (int r = 0; r < robots_; ++r) {
      truth_[r].theta = wrap_angle(truth_[r].theta + turn);
      for (int i : seen) in.observations[r].push_back(observe(r, i));
    }
    return in;
  }

 private:
  // the exact pixels of landmark i in robot r's camera, and what the camera derives from them
  StereoObservation observe(int r, int i) const {
    const Pose2& p = truth_[r];
    const Eigen::Vector3d d = landmarks_[i] - Eigen::Vector3d(p.x, p.y, 0.0);
    const double c = std::cos(p.theta), s = std::sin(p.theta);
    const Eigen::Vector3d offset(camera_.offset_x, camera_.offset_y, camera_.offset_z);
    const Eigen::Vector3d in_camera = Eigen::Vector3d(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z()) - offset;
    StereoObservation o;
    o.landmark_id = i;
    o.pixel = stereo_project(in_camera, camera_);
    o.point = stereo_back_project(o.pixel, camera_) + offset;
    o.covariance = stereo_covariance(o.pixel, camera_);
    return o;
  }

  CameraConfig camera_;
  int robots_ = 0;
  int step_ = 0;
  std::vector<Pose2> truth_;
  std::vector<Eigen::Vector3d> landmarks_;
};

}  // namespace explora::bench

// What to draw at each step of a recorded trial, read once from the store (read-only): the
// scenario, the configuration, every robot step, the grid snapshots, the plans and the final
// landmark estimates. 2D and 3D views and videos all draw from a Frame.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "explora/config.h"
#include "explora/scenario.h"
#include "explora/store.h"
#include "explora/world.h"

namespace explora::render {

/// The latest PLAN event of a robot: its target and its path (subsampled, metres).
struct Plan {
  int step = -1;  // -1: no plan yet
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> path;
};

/// One robot at a frame's step.
struct RobotFrame {
  int robot = 0;
  RobotStepRecord record;
  int trajectory_length = 0;  // points of TrialFrames::true_path/estimated_path up to this step
  const Plan* plan = nullptr; // latest plan at or before the step, null when none
};

/// Everything drawn at one step. Pointers refer into the TrialFrames that made the frame.
struct Frame {
  int step = 0;
  double time = 0.0;               // s, simulated
  double explored_fraction = 0.0;  // of the reachable free space
  bool final = false;              // the trial's last recorded step (estimated landmarks shown)
  const StoredGrid* grid = nullptr;  // latest snapshot at or before the step; null before the first
  const std::vector<int>* frontier_cells = nullptr;  // frontier cells of that grid
  std::vector<RobotFrame> robots;
};

class TrialFrames {
 public:
  /// Reads a trial. Throws InputError naming the database and trial when it is not stored or has
  /// no robot steps.
  static std::unique_ptr<TrialFrames> load(const Store& store, const std::string& trial_id);
  TrialFrames(const TrialFrames&) = delete;
  TrialFrames& operator=(const TrialFrames&) = delete;

  const StoredTrial& trial() const { return trial_; }
  const Scenario& scenario() const { return scenario_; }
  const TrialConfig& config() const { return config_; }
  const World& world() const { return *world_; }
  const std::vector<LandmarkEstimate>& landmark_estimates() const { return landmarks_; }
  /// Final landmark map error (rms, m) from the stored metrics; NaN when there is none.
  double map_error_rms() const { return map_error_rms_; }

  /// The recorded steps in increasing order (those with robot rows).
  const std::vector<int>& steps() const { return steps_; }
  int first_step() const { return steps_.front(); }
  int last_step() const { return steps_.back(); }
  /// The frame at `step` (the last recorded step at or before it; the first one before that).
  Frame frame(int step) const;

  /// Each robot's true and estimated positions, one per recorded step.
  const std::vector<Eigen::Vector2d>& true_path(int robot) const { return true_paths_[robot]; }
  const std::vector<Eigen::Vector2d>& estimated_path(int robot) const { return estimated_paths_[robot]; }
  int robot_count() const { return static_cast<int>(robot_steps_.size()); }

 private:
  TrialFrames() = default;

  StoredTrial trial_;
  Scenario scenario_;
  TrialConfig config_;
  std::unique_ptr<World> world_;
  std::vector<int> steps_;
  std::vector<StoredTeamStep> team_steps_;  // by step
  std::vector<std::vector<StoredRobotStep>> robot_steps_;  // [robot], by step
  std::vector<std::vector<Eigen::Vector2d>> true_paths_, estimated_paths_;
  std::vector<std::vector<Plan>> plans_;  // [robot], by step
  std::vector<StoredGrid> grids_;         // by step
  std::vector<std::vector<int>> frontiers_;  // per grid
  std::vector<LandmarkEstimate> landmarks_;
  double map_error_rms_ = 0.0;
};


}  // namespace explora::render

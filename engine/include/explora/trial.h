// One trial: the step loop of true motion, sensors, SLAM, occupancy grid, planner and
// controller, and the records it emits. A trial is a pure function of (scenario, configuration,
// seed): the same inputs give the same bits whatever else runs beside it.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "explora/config.h"
#include "explora/memory_budget.h"
#include "explora/metrics.h"
#include "explora/planner.h"
#include "explora/scenario.h"
#include "explora/slam.h"
#include "explora/world.h"

namespace explora {

/// Identity and inputs of a trial, stored before its first step.
struct TrialInfo {
  std::string trial_id;        // 16 hex digits, from scenario content + configuration (seed included)
  std::string scenario_name;
  std::string scenario_hash;
  std::string scenario_content;
  std::string planner;
  std::string slam;
  int robots = 0;
  std::uint64_t seed = 0;
  std::string config_json;     // the full configuration, config_to_json
  std::string code_version;
  std::vector<Pose2> start_poses;
};

/// One robot at the end of a step.
struct RobotStepRecord {
  Pose2 true_pose;
  Pose2 estimated_pose;
  Eigen::Matrix3d pose_covariance = Eigen::Matrix3d::Zero();
  VelocityCommand command;       // commanded for the next step
  bool has_goal = false;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  int laser_hits = 0;            // beams with an echo
  int observations = 0;          // landmarks seen
  bool collided = false;         // the commanded motion was blocked by a wall
  std::string behaviour;
};

/// The team at the end of a step.
struct TeamStepRecord {
  int step = 0;
  double time = 0.0;             // s, simulated
  double explored_fraction = 0;  // of the reachable free space, against truth
  int frontier_cells = 0;
  int known_cells = 0;
  int landmarks_mapped = 0;
  SlamStepStats slam;
  double nees = 0.0;  // sum over robots of the pose NEES (x, y, theta) against the truth; 0 without SLAM
  int nees_dof = 0;   // 3 per robot whose covariance was invertible
};

struct StepRecord {
  TeamStepRecord team;
  std::vector<RobotStepRecord> robots;
  std::vector<Event> events;
};

/// A recorder could not write (a full disk, a read-only database). Not a failure of the trial:
/// Trial::run passes it on instead of recording the trial as failed, and the campaign counts it
/// as an error left for a rerun.
class RecorderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The trial is being recorded by another live process on this host (or another recorder of this
/// one): nothing was written or removed, and the trial is left to that recorder.
class TrialBusyError : public RecorderError {
 public:
  using RecorderError::RecorderError;
};

/// Receives what a trial produces. The store implements it; a benchmark may pass none. Any
/// method may throw RecorderError.
class TrialRecorder {
 public:
  virtual ~TrialRecorder() = default;
  virtual void begin(const TrialInfo& info) = 0;
  virtual void record_step(const StepRecord& record) = 0;
  /// A snapshot of the estimated grid (CellState per cell).
  virtual void record_grid(int step, const GridGeometry& geometry, const std::vector<std::uint8_t>& states) = 0;
  virtual void record_landmarks(const std::vector<LandmarkEstimate>& landmarks) = 0;
  /// The trial ended (finished or failed); everything it recorded becomes visible at once.
  virtual void finish(const TrialResult& result) = 0;
};

/// The stable id of a trial: FNV-1a over the scenario content hash and the configuration JSON.
std::string make_trial_id(const Scenario& scenario, const TrialConfig& config);

class Trial {
 public:
  /// Validates the configuration, checks the memory estimate against limits (before allocating
  /// anything), compiles the world, places the robots. Throws InputError for bad input or a trial
  /// over budget. scenario must outlive the trial.
  Trial(const Scenario& scenario, const TrialConfig& config, const ResourceLimits& limits = {});
  ~Trial();
  Trial(const Trial&) = delete;
  Trial& operator=(const Trial&) = delete;

  const TrialInfo& info() const;
  /// Advances one step; false once the trial has ended.
  bool step(TrialRecorder* recorder = nullptr);
  /// Runs to the end, recording into `recorder` when given. A TrialFailure inside a step ends the
  /// trial as failed (recorded, not thrown). Once `stop` reads true (checked before each step) the
  /// trial is abandoned: the result keeps status "running" and the recorder is not finished, so
  /// the store keeps it as running and a later run of the same trial replaces it.
  TrialResult run(TrialRecorder* recorder = nullptr, const std::atomic<bool>* stop = nullptr);
  bool finished() const;
  const TrialResult& result() const;

  // read access for tests and tools
  const World& world() const;
  const OccupancyGrid& grid() const;
  const TeamEstimate& estimate() const;
  const std::vector<Pose2>& true_poses() const;
  int steps_done() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// Runs one trial from start to end; convenience over Trial.
TrialResult run_trial(const Scenario& scenario, const TrialConfig& config, TrialRecorder* recorder = nullptr,
                      const ResourceLimits& limits = {});

}  // namespace explora

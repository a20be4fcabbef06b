// The localisation and mapping seam. A back end sees only sensor data (odometry increments and
// stereo observations of every robot) and produces the team estimate that the grid and the
// planners use. Designed for a joint multi-robot EKF and a particle filter: one object serves
// the whole team, and one step consumes every robot's data at once.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "explora/config_section.h"
#include "explora/geometry.h"
#include "explora/robot.h"
#include "explora/stereo_camera.h"
#include "explora/validator.h"

namespace explora {

struct TrialConfig;

/// The defaults of the settings of every back end registered now (register_slam_backend).
SettingsList registered_backend_settings();

struct SlamConfig {
  std::string backend = "none";  // none (ground-truth pose) | ekf | pf, as registered
  SettingsList backends = registered_backend_settings();  // slam.ekf.*, slam.pf.*: each back end's own

  /// The settings a back end registered (EkfConfig, visited as slam.ekf.*, say).
  template <class Config> Config& settings() { return backends.get<Config>(); }
  template <class Config> const Config& settings() const { return backends.get<Config>(); }

  template <class V> void visit(V& v) {
    v.field("backend", backend, "", "SLAM back end (explora list)");
    backends.visit(v);
  }
  void validate(Validator& check) const;
};

/// One landmark of the estimated map.
struct LandmarkEstimate {
  int id = -1;       // the back end's own id
  int true_id = -1;  // id carried by the observation that created it (for metrics only)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// The team's estimate after a step.
struct TeamEstimate {
  std::vector<Pose2> poses;                       // per robot
  std::vector<Eigen::Matrix3d> pose_covariances;  // per robot, (x, y, theta)
  std::vector<LandmarkEstimate> landmarks;
  // per robot, the ids (LandmarkEstimate::id) of the landmarks its observations of the last step
  // updated or started; empty when the back end does not say (what anchors the grid's submaps,
  // GridConfig::anchoring)
  std::vector<std::vector<int>> observed_landmarks;
};

/// Everything a back end receives for one step.
struct SlamStepInput {
  int step = 0;
  std::vector<OdometryIncrement> odometry;                  // per robot, since the previous step
  std::vector<std::vector<StereoObservation>> observations;  // per robot
  // true poses; read ONLY by the ground-truth back end `none`, never by a real estimator
  const std::vector<Pose2>* oracle_poses = nullptr;
};

/// What happened inside the back end during a step (counted per step in the store).
struct SlamStepStats {
  int matched = 0;
  int new_landmarks = 0;
  int rejected = 0;
  double nis = 0.0;  // normalised innovation squared of the step's update (0 when none)
  int nis_dof = 0;
  // association against the true ids the observations carry (for metrics only)
  int true_matches = 0;       // matched to a landmark of the same true landmark
  int false_matches = 0;      // matched to a landmark of another true landmark
  int missed_matches = 0;     // not matched although the map holds its true landmark
  int duplicates = 0;         // of those, started a second landmark of it
  int capacity_rejected = 0;  // new landmarks refused because the map was full (max_landmarks)
};

class SlamBackend {
 public:
  virtual ~SlamBackend() = default;
  virtual std::string name() const = 0;
  /// Starts the estimate at known start poses (which fixes the global frame).
  virtual void initialize(const std::vector<Pose2>& start_poses) = 0;
  virtual void step(const SlamStepInput& input) = 0;
  virtual const TeamEstimate& estimate() const = 0;
  virtual SlamStepStats last_step_stats() const { return {}; }
  /// Whether estimate().observed_landmarks says which landmarks each robot observed (what
  /// anchors the grid's submaps, GridConfig::anchoring; without it the grid is the plain one).
  virtual bool reports_observed_landmarks() const { return false; }
};

using SlamFactory = std::function<std::unique_ptr<SlamBackend>(const TrialConfig& config)>;

/// What a back end's state may grow to in a trial (the memory budget, docs/reliability.md).
struct SlamMemory {
  double bytes = 0;
  std::string what;  // what the bytes count, in words
};
/// The estimate from the team size, the scenario's landmark count and the configuration.
using SlamMemoryEstimate = std::function<SlamMemory(const TrialConfig& config, double scenario_landmarks)>;

struct SlamRegistration {
  std::string name;
  std::string description;
  SlamFactory factory;
  /// Empty: the back end's state is not estimated (counted as 0 bytes, and said so).
  SlamMemoryEstimate memory = {};
  /// The back end's own settings with their defaults, visited as slam.<settings_key>.*
  /// (SettingsOf<EkfConfig>, say); none when null. SlamConfig gets them from here.
  std::string settings_key = {};
  std::shared_ptr<const SettingsSection> settings = {};
};

/// Registers a back end by name; a later registration under the same name replaces it. Throws
/// std::invalid_argument for settings without a settings_key, or with one that a field of
/// SlamConfig or another back end's settings already use.
void register_slam_backend(SlamRegistration registration);
/// Registered back ends, sorted by name.
std::vector<SlamRegistration> slam_backends();
/// Builds the back end named by config.slam.backend; throws InputError for an unknown name.
std::unique_ptr<SlamBackend> make_slam_backend(const TrialConfig& config);
/// The registered back end's own memory estimate for config.slam.backend.
SlamMemory slam_memory_estimate(const TrialConfig& config, double scenario_landmarks);

}  // namespace explora

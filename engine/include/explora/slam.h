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

#include "explora/geometry.h"
#include "explora/robot.h"
#include "explora/stereo_camera.h"
#include "explora/validator.h"

namespace explora {

struct TrialConfig;

/// The joint EKF back end `ekf`.
struct EkfConfig {
  // appearance (descriptor and chi-square gate, the original tool's) | known (true ids) | nn
  // (nearest neighbour) | jcbb; typically appearance
  std::string association = "appearance";
  double descriptor_threshold = 0.5;     // appearance: descriptor distance under which landmarks may match; typically 0.5
  std::string nearest_by = "descriptor"; // appearance: descriptor | mahalanobis, the candidate taken; typically descriptor
  double gate_quantile = 0.99;           // chi-square quantile of the matching gate; typically 0.99
  double new_landmark_quantile = 0.9999; // chi-square quantile beyond which an observation is a new landmark; typically 0.9999
  int confirm_after = 1;                 // count, sightings before a landmark is exported; typically 1 (off)
  int max_landmarks = 1000;              // count, landmarks the state holds at most; typically 1000
  bool joseph = true;                    // Joseph-form covariance update; typically true
  std::string measurement_space = "pixel";  // pixel (column, row, disparity) | point (back-projected 3D point); typically pixel
  bool first_estimate_jacobians = true;  // Jacobians at each landmark's first estimate (FEJ-EKF); typically true
  double new_landmark_max_depth = 3.0;   // m, observations measured deeper start no landmark (0 = no limit); typically 3

  template <class V> void visit(V& v) {
    v.field("association", association, "", "data association: appearance, known, nn or jcbb");
    v.field("descriptor_threshold", descriptor_threshold, "1",
            "appearance: descriptor distance under which a landmark may match");
    v.field("nearest_by", nearest_by, "", "appearance: take the candidate nearest by descriptor or by mahalanobis distance");
    v.field("gate_quantile", gate_quantile, "1", "chi-square quantile of the matching gate");
    v.field("new_landmark_quantile", new_landmark_quantile, "1",
            "chi-square quantile beyond which an unmatched observation starts a landmark");
    v.field("confirm_after", confirm_after, "count", "sightings before a landmark is exported (1 = at once)");
    v.field("max_landmarks", max_landmarks, "count", "landmarks the state holds at most");
    v.field("joseph", joseph, "", "Joseph-form covariance update");
    v.field("measurement_space", measurement_space, "",
            "filter the stereo pixels (pixel) or the back-projected 3D point (point, the original tool's)");
    v.field("first_estimate_jacobians", first_estimate_jacobians, "",
            "Jacobians at each landmark's first estimate and each robot's propagated pose (FEJ-EKF)");
    v.field("new_landmark_max_depth", new_landmark_max_depth, "m",
            "observations measured deeper than this start no landmark (0 = no limit)");
  }
  void validate(Validator& check) const;
};

/// The particle-filter back end `pf` (FastSLAM 1.0 or 2.0, reference 4.3). Its random stream
/// is StreamKind::kSlam of the trial seed.
struct PfConfig {
  int particles = 100;                    // count, for the whole team; typically 100
  std::string proposal = "fastslam2";     // fastslam1 (odometry) | fastslam2 (measurement-informed); typically fastslam2
  double resample_threshold = 0.5;        // 1, resample when ESS < this * particles; typically 0.5
  std::string association = "ml";         // known (true ids) | ml (maximum likelihood in a gate); typically ml
  double gate_quantile = 0.99;            // chi-square quantile of the matching gate; typically 0.99
  double new_landmark_quantile = 0.9999;  // chi-square quantile beyond which an observation is a new landmark; typically 0.9999
  std::string estimate = "mean";          // mean (weighted cloud) | best (highest cumulative likelihood); typically mean
  std::string measurement_space = "pixel";  // pixel (column, row, disparity) | point (back-projected 3D point); typically pixel
  double proposal_inflation = 1.0;  // 1, factor on the motion noise covariance the proposal draws from; typically 1
  double roughening = 0.0;          // 1, jitter after resampling, in standard deviations of the cloud (x, y, theta); typically 0

  template <class V> void visit(V& v) {
    v.field("particles", particles, "count", "particles for the whole team");
    v.field("proposal", proposal, "", "fastslam1 (odometry proposal) or fastslam2 (measurement-informed)");
    v.field("resample_threshold", resample_threshold, "1", "resample when the effective sample size < this * particles");
    v.field("association", association, "", "data association per particle: known or ml");
    v.field("gate_quantile", gate_quantile, "1", "chi-square quantile of the matching gate");
    v.field("new_landmark_quantile", new_landmark_quantile, "1",
            "chi-square quantile beyond which an unmatched observation starts a landmark");
    v.field("estimate", estimate, "", "team estimate: mean (weighted cloud) or best particle");
    v.field("measurement_space", measurement_space, "",
            "weigh and update by the stereo pixels (pixel) or the back-projected 3D point (point)");
    v.field("proposal_inflation", proposal_inflation, "1", "factor on the motion noise covariance of the proposal");
    v.field("roughening", roughening, "1", "jitter added to each pose after resampling, in cloud standard deviations");
  }
  void validate(Validator& check) const;
};

struct SlamConfig {
  std::string backend = "none";  // none (ground-truth pose) | ekf | pf, as registered
  EkfConfig ekf;
  PfConfig pf;

  template <class V> void visit(V& v) {
    v.field("backend", backend, "", "SLAM back end (explora list)");
    v.section("ekf", ekf);
    v.section("pf", pf);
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
};

/// Registers a back end by name; a later registration under the same name replaces it.
void register_slam_backend(SlamRegistration registration);
/// Registered back ends, sorted by name.
std::vector<SlamRegistration> slam_backends();
/// Builds the back end named by config.slam.backend; throws InputError for an unknown name.
std::unique_ptr<SlamBackend> make_slam_backend(const TrialConfig& config);
/// The registered back end's own memory estimate for config.slam.backend.
SlamMemory slam_memory_estimate(const TrialConfig& config, double scenario_landmarks);

}  // namespace explora

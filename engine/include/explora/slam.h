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
  std::string association = "nn";        // known (true ids) | nn (nearest neighbour) | jcbb; typically nn
  double gate_quantile = 0.99;           // chi-square quantile of the matching gate; typically 0.99
  double new_landmark_quantile = 0.9999; // chi-square quantile beyond which an observation is a new landmark; typically 0.9999
  int confirm_after = 1;                 // count, sightings before a landmark is exported; typically 1 (off)
  int max_landmarks = 1000;              // count, landmarks the state holds at most; typically 1000
  bool joseph = true;                    // Joseph-form covariance update; typically true

  template <class V> void visit(V& v) {
    v.field("association", association, "", "data association: known, nn or jcbb");
    v.field("gate_quantile", gate_quantile, "1", "chi-square quantile of the matching gate");
    v.field("new_landmark_quantile", new_landmark_quantile, "1",
            "chi-square quantile beyond which an unmatched observation starts a landmark");
    v.field("confirm_after", confirm_after, "count", "sightings before a landmark is exported (1 = at once)");
    v.field("max_landmarks", max_landmarks, "count", "landmarks the state holds at most");
    v.field("joseph", joseph, "", "Joseph-form covariance update");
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

  template <class V> void visit(V& v) {
    v.field("particles", particles, "count", "particles for the whole team");
    v.field("proposal", proposal, "", "fastslam1 (odometry proposal) or fastslam2 (measurement-informed)");
    v.field("resample_threshold", resample_threshold, "1", "resample when the effective sample size < this * particles");
    v.field("association", association, "", "data association per particle: known or ml");
    v.field("gate_quantile", gate_quantile, "1", "chi-square quantile of the matching gate");
    v.field("new_landmark_quantile", new_landmark_quantile, "1",
            "chi-square quantile beyond which an unmatched observation starts a landmark");
    v.field("estimate", estimate, "", "team estimate: mean (weighted cloud) or best particle");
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

struct SlamRegistration {
  std::string name;
  std::string description;
  SlamFactory factory;
};

/// Registers a back end by name; a later registration under the same name replaces it.
void register_slam_backend(SlamRegistration registration);
/// Registered back ends, sorted by name.
std::vector<SlamRegistration> slam_backends();
/// Builds the back end named by config.slam.backend; throws InputError for an unknown name.
std::unique_ptr<SlamBackend> make_slam_backend(const TrialConfig& config);

}  // namespace explora

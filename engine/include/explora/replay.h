// Running a SLAM back end on recorded data (the UTIAS MRCLAM dataset) instead of the simulator:
// one joint EKF or one FastSLAM particle filter over the team (range-bearing landmarks), started at the ground-truth start poses
// with zero covariance, predicted from the odometry and updated from the sightings, with dead
// reckoning alongside. The replay is recorded as a trial like any other (scenario
// "mrclam-dataset6", planner "replay"), so render and report read it the same way.
#pragma once

#include <string>
#include <vector>

#include "explora/metrics.h"
#include "explora/mrclam.h"
#include "explora/slam.h"
#include "explora/slam/ekf.h"
#include "explora/slam/pf.h"
#include "explora/trial.h"
#include "explora/validator.h"

namespace explora {

/// A replay's filter and noise settings. Velocity noise is white noise on (v, w) with the
/// standard deviation a 1 s average of it has: over a sample of dt the variance is
/// sigma^2 * (1 s / dt), so the result does not depend on the odometry rate. Defaults come from
/// dataset 6 against its ground truth (docs/replay.md).
struct ReplayConfig {
  std::string backend = "ekf";         // ekf (joint EKF) | pf (FastSLAM particle filter); typically ekf
  // the back ends' own settings, validated by their own rules; the barcodes give known ids
  EkfConfig ekf = replay_defaults(EkfConfig{});
  PfConfig pf = replay_defaults(PfConfig{});
  double outlier_quantile = 0.999;    // sightings with NIS above this chi2(2) quantile are left out (1 = keep all); typically 0.999
  double v_stddev = 0.02;             // m/s, 1 s average, at rest; typically 0.02
  double v_stddev_per_v = 0.2;        // 1, grows with |v|; typically 0.2
  double w_stddev = 0.02;             // rad/s, 1 s average, at rest; typically 0.02
  double w_stddev_per_w = 0.25;       // 1, grows with |w|; typically 0.25
  double range_stddev = 0.1;          // m at range 0; typically 0.1
  double range_stddev_per_m = 0.08;   // m per m of range; typically 0.08
  double bearing_stddev = 0.015;      // rad; typically 0.015
  double record_period = 0.5;         // s between recorded steps; typically 0.5
  double duration = 0.0;              // s replayed from the start (0 = all of it); typically 0
  int seed = 1;                       // pf: root of the filter's random stream; typically 1

  template <class V> void visit(V& v) {
    v.field("backend", backend, "", "SLAM back end: ekf or pf");
    v.section("ekf", ekf);
    v.section("pf", pf);
    v.field("outlier_quantile", outlier_quantile, "1", "sightings with NIS above this chi2(2) quantile are left out (1 = none)");
    v.field("v_stddev", v_stddev, "m/s", "forward speed noise at rest (1 s average)");
    v.field("v_stddev_per_v", v_stddev_per_v, "1", "forward speed noise per m/s of speed");
    v.field("w_stddev", w_stddev, "rad/s", "turn rate noise at rest (1 s average)");
    v.field("w_stddev_per_w", w_stddev_per_w, "1", "turn rate noise per rad/s of turn rate");
    v.field("range_stddev", range_stddev, "m", "range noise at range 0");
    v.field("range_stddev_per_m", range_stddev_per_m, "m/m", "range noise growth with range");
    v.field("bearing_stddev", bearing_stddev, "rad", "bearing noise");
    v.field("record_period", record_period, "s", "time between recorded steps");
    v.field("duration", duration, "s", "time replayed from the start (0 = all)");
    v.field("seed", seed, "", "pf: root seed of the filter's random stream");
  }
  void validate(Validator& check) const;
  /// Sets the association of both back ends from the replay's short names: known (barcodes) or
  /// nn (the EKF's nearest neighbour, the particle filter's maximum likelihood).
  void set_association(const std::string& name);

 private:
  static EkfConfig replay_defaults(EkfConfig c) {
    c.association = "known";
    c.new_landmark_max_depth = 0.0;  // a stereo limit: range-bearing sightings are Gaussian at any range
    return c;
  }
  static PfConfig replay_defaults(PfConfig c) {
    c.association = "known";
    return c;
  }
};

/// Throws InputError naming the first broken rule of `config`.
void validate_replay_config(const ReplayConfig& config);
/// Applies one `key=value` override to `config` (InputError for an unknown key or a bad value).
void apply_replay_override(ReplayConfig& config, const std::string& assignment);
nlohmann::ordered_json replay_config_to_json(const ReplayConfig& config);

/// Per robot figures of a replay (also in the metrics JSON as per-robot vectors).
struct ReplayRobotSummary {
  double ate_rms_m = kNoValue;                 // EKF, at the recorded steps with ground truth
  double dead_reckoning_ate_rms_m = kNoValue;  // odometry alone from the same start
  double final_error_m = kNoValue;             // EKF position error at the last step with ground truth
  double nees_mean = kNoValue;                 // pose NEES (3 dof) averaged over the steps
  double nees_in_bounds_fraction = kNoValue;   // steps inside the two-sided 95% chi2(3) bounds
  int sightings = 0;                           // landmark sightings replayed
  int sightings_used = 0;                      // of which went into an update or started a landmark
};

struct ReplayResult {
  TrialInfo info;
  TrialResult result;  // the metrics as recorded
  std::vector<ReplayRobotSummary> robots;
  double start_time = 0.0;  // s, Unix time of step 0
  double duration = 0.0;    // s replayed
};

/// The scenario YAML a replay records: bounds and walls around the arena, the true landmarks
/// (z = 0, id = subject - 6) and the true start poses. It passes parse_scenario.
std::string mrclam_scenario_yaml(const MrclamDataset& data, double start_time);
/// Unix time of step 0: the latest first ground-truth sample over the robots.
double mrclam_start_time(const MrclamDataset& data);

/// Identity of the trial a replay records (computed without running it, to look it up first).
TrialInfo mrclam_trial_info(const MrclamDataset& data, const ReplayConfig& config);

/// Replays the whole dataset (or config.duration of it) with the joint EKF, recording into
/// `recorder` when given. A filter that turns numerically unhealthy ends the trial as failed
/// (recorded, not thrown). Throws InputError for a bad configuration.
ReplayResult replay_mrclam(const MrclamDataset& data, const ReplayConfig& config, TrialRecorder* recorder = nullptr);

}  // namespace explora

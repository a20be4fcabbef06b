// Monte-Carlo consistency of a SLAM back end (Bailey, Nieto, Guivant, Stevens and Nebot, IROS
// 2006): one true trajectory, many runs of the back end on fresh sensor noise, and the pose NEES
// averaged over the runs at every step against its two-sided chi-square band. A consistent
// filter keeps that average inside the band on about 95 % of the steps.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "explora/config.h"
#include "explora/geometry.h"
#include "explora/scenario.h"
#include "explora/validator.h"

namespace explora {

struct ConsistencyOptions {
  int runs = 50;                    // count, Monte-Carlo runs; typically 50
  double duration_s = 300.0;        // s, simulated length of the trajectory; typically 300
  std::uint64_t noise_seed = 1000;  // run i draws its noise from the trial streams of noise_seed + i
  int threads = 0;                  // worker threads, 0 = one per core; the result does not depend on it

  void validate(Validator& check) const;
};

/// The true poses of every robot at every step: [step][robot], step 0 the start. The team explores
/// with the true pose (the configured planner, `slam none`); a trajectory that ends before
/// `duration_s` goes on by driving its path back and forth (a turn in place at each end), so
/// that long runs revisit old landmarks as exploration does.
using Trajectory = std::vector<std::vector<Pose2>>;
Trajectory reference_trajectory(const Scenario& scenario, const TrialConfig& config, double duration_s);

struct ConsistencyResult {
  int runs = 0;
  int robots = 0;
  int steps = 0;                // steps after the start
  double band_lo = 0, band_hi = 0;  // two-sided 95 % band of the run-averaged 3-dof NEES
  // [step * robots + robot] for step 1..steps (index step - 1): the NEES averaged over the runs,
  // NaN where some run had no invertible covariance (the known start)
  std::vector<double> mean_nees;
  double fraction_in_band = 0;  // of the robot-steps with a defined average
  double fraction_above_band = 0;  // overconfident steps: the average above the band
  double fraction_below_band = 0;  // underconfident steps: below the band
  double nees_mean = 0;         // over every run, robot and step
  double single_run_in_bounds = 0;  // fraction of run-robot-steps inside the 95 % chi2(3) bounds
  // the error of each pose axis divided by its standard deviation, over every run, robot and step:
  // a consistent, unbiased filter gives mean 0 and RMS 1
  Eigen::Vector3d normalised_error_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d normalised_error_rms = Eigen::Vector3d::Zero();
  double landmark_nees_mean = 0;  // 3-dof NEES of the final landmarks (with a true id), over the runs
  std::vector<double> run_nees_mean;  // per run, its pose NEES averaged over robots and steps
  double wall_s = 0;              // wall time of the runs
};

/// Runs the back end of `config.slam` `options.runs` times along `trajectory`, each run with the
/// odometry and stereo noise of the trial streams of its own seed (the laser, the grid and the
/// planner do not take part). Deterministic for any thread count.
ConsistencyResult run_consistency(const Scenario& scenario, const TrialConfig& config, const Trajectory& trajectory,
                                  const ConsistencyOptions& options);

}  // namespace explora

// Monte-Carlo consistency runs: the reference trajectory, then the back end on fresh noise.
#include "explora/consistency.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

#include "explora/appearance.h"
#include "explora/error.h"
#include "explora/rng.h"
#include "explora/robot.h"
#include "explora/slam.h"
#include "explora/stereo_camera.h"
#include "explora/trial.h"
#include "explora/world.h"
#include "explora/chi_square.h"

namespace explora {

void ConsistencyOptions::validate(Validator& check) const {
  check.ge("runs", runs, 2);
  check.gt("duration_s", duration_s, 0.0);
  check.ge("threads", threads, 0);
}

namespace {

// the robot turning in place from `from` by `angle` (either sign) at most w_max per step
void turn_in_place(std::vector<Pose2>& path, double angle, double step_angle) {
  const Pose2 start = path.back();
  const int steps = static_cast<int>(std::ceil(std::abs(angle) / step_angle - 1e-9));
  for (int i = 1; i <= steps; ++i) {
    Pose2 p = start;
    p.theta = wrap_angle(start.theta + angle * static_cast<double>(i) / steps);
    path.push_back(p);
  }
}

// one robot's explored path driven back and forth until it holds `length` poses
std::vector<Pose2> ping_pong(const std::vector<Pose2>& forward, std::size_t length, double step_angle) {
  std::vector<Pose2> path = forward;
  const int last = static_cast<int>(forward.size()) - 1;
  bool backwards = false;
  while (path.size() < length) {
    // turning round flips the heading, so the reversed path is driven forwards again
    turn_in_place(path, M_PI, step_angle);
    backwards = !backwards;
    if (backwards) {
      for (int k = last - 1; k >= 0 && path.size() < length; --k)
        path.push_back({forward[k].x, forward[k].y, wrap_angle(forward[k].theta + M_PI)});
    } else {
      for (int k = 1; k <= last && path.size() < length; ++k) path.push_back(forward[k]);
    }
  }
  path.resize(length);
  return path;
}

struct RunOutcome {
  std::vector<double> nees;  // [step * robots + robot], NaN where undefined
  double nees_sum = 0;
  long nees_count = 0, in_bounds = 0;
  Eigen::Vector3d z_sum = Eigen::Vector3d::Zero(), z_sq = Eigen::Vector3d::Zero();
  double landmark_nees_sum = 0;
  long landmark_count = 0;
};

RunOutcome run_once(const Scenario& scenario, const World& world, TrialConfig config, const Trajectory& traj,
                    std::uint64_t seed) {
  config.seed = seed;
  const int robots = static_cast<int>(traj.front().size());
  const int steps = static_cast<int>(traj.size()) - 1;
  std::vector<Rng> odometry_rng, camera_rng, descriptor_rng;
  for (int r = 0; r < robots; ++r) {
    odometry_rng.push_back(Rng::stream(seed, StreamKind::kOdometry, r));
    camera_rng.push_back(Rng::stream(seed, StreamKind::kCamera, r));
    descriptor_rng.push_back(Rng::stream(seed, StreamKind::kDescriptorNoise, r));
  }
  const std::vector<Descriptor> descriptors = landmark_descriptors(scenario.landmarks, config.appearance, seed);
  std::unique_ptr<SlamBackend> slam = make_slam_backend(config);
  slam->initialize(traj.front());
  const double lo = chi2_quantile(0.025, 3), hi = chi2_quantile(0.975, 3);
  SlamStepInput input;
  input.odometry.assign(robots, {});
  input.observations.assign(robots, {});
  RunOutcome out;
  out.nees.assign(static_cast<std::size_t>(steps) * robots, std::numeric_limits<double>::quiet_NaN());
  for (int k = 1; k <= steps; ++k) {
    for (int r = 0; r < robots; ++r) {
      input.odometry[r] = sample_odometry(odometry_increment(traj[k - 1][r], traj[k][r], config.odometry.reverse == "negative"),
                                          config.odometry, odometry_rng[r]);
      simulate_stereo(world, traj[k][r], config.camera, camera_rng[r], input.observations[r],
                      {&descriptors, config.appearance.noise, &descriptor_rng[r]});
    }
    input.step = k;
    input.oracle_poses = &traj[k];
    slam->step(input);
    const TeamEstimate& est = slam->estimate();
    for (int r = 0; r < robots; ++r) {
      const Eigen::Matrix3d& p = est.pose_covariances[r];
      if (!(p.determinant() > 1e-18)) continue;
      const Eigen::Vector3d e(est.poses[r].x - traj[k][r].x, est.poses[r].y - traj[k][r].y,
                              wrap_angle(est.poses[r].theta - traj[k][r].theta));
      const double nees = e.dot(p.ldlt().solve(e));
      out.nees[static_cast<std::size_t>(k - 1) * robots + r] = nees;
      out.nees_sum += nees;
      ++out.nees_count;
      out.in_bounds += nees >= lo && nees <= hi;
      const Eigen::Vector3d z = e.cwiseQuotient(p.diagonal().cwiseSqrt());
      out.z_sum += z;
      out.z_sq += z.cwiseAbs2();
    }
  }
  // landmark NEES of the final map, against the landmark each estimate was created from
  std::vector<const Landmark*> by_id;
  for (const Landmark& l : scenario.landmarks) {
    if (l.id >= static_cast<int>(by_id.size())) by_id.resize(l.id + 1, nullptr);
    by_id[l.id] = &l;
  }
  for (const LandmarkEstimate& l : slam->estimate().landmarks) {
    if (l.true_id < 0 || l.true_id >= static_cast<int>(by_id.size()) || !by_id[l.true_id]) continue;
    if (!(l.covariance.determinant() > 1e-30)) continue;
    const Eigen::Vector3d e = l.position - by_id[l.true_id]->position;
    out.landmark_nees_sum += e.dot(l.covariance.ldlt().solve(e));
    ++out.landmark_count;
  }
  return out;
}

}  // namespace

Trajectory reference_trajectory(const Scenario& scenario, const TrialConfig& config, double duration_s) {
  TrialConfig c = config;
  c.slam.backend = "none";
  const std::size_t length = static_cast<std::size_t>(std::llround(duration_s / c.simulation.dt)) + 1;
  c.simulation.max_steps = static_cast<int>(length);
  Trial trial(scenario, c);
  Trajectory forward{trial.true_poses()};
  while (forward.size() < length && trial.step()) forward.push_back(trial.true_poses());
  if (forward.size() < 2) throw TrialFailure(0, "the reference trajectory has no step");
  const int robots = static_cast<int>(forward.front().size());
  Trajectory out(length, std::vector<Pose2>(robots));
  for (int r = 0; r < robots; ++r) {
    std::vector<Pose2> path;
    for (const auto& poses : forward) path.push_back(poses[r]);
    path = ping_pong(path, length, c.robot.w_max * c.simulation.dt);
    for (std::size_t k = 0; k < length; ++k) out[k][r] = path[k];
  }
  return out;
}

ConsistencyResult run_consistency(const Scenario& scenario, const TrialConfig& config, const Trajectory& trajectory,
                                  const ConsistencyOptions& options) {
  Validator check;
  options.validate(check);
  if (!check.issues().empty())
    throw InputError({"consistency", 0, 0}, check.issues().front().field, check.issues().front().value,
                     check.issues().front().rule);
  validate_config(config);
  if (trajectory.size() < 2 || trajectory.front().empty())
    throw InputError({"consistency", 0, 0}, "trajectory", std::to_string(trajectory.size()), "needs at least 2 poses");
  const World world(scenario, config.grid.resolution, config.grid.margin);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<RunOutcome> runs(options.runs);
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    for (int i = next++; i < options.runs; i = next++) {
      try {
        runs[i] = run_once(scenario, world, config, trajectory, options.noise_seed + static_cast<std::uint64_t>(i));
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  const int threads = std::max(1, std::min(options.runs, options.threads > 0 ? options.threads
                                                                              : static_cast<int>(std::thread::hardware_concurrency())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);

  ConsistencyResult res;
  res.runs = options.runs;
  res.robots = static_cast<int>(trajectory.front().size());
  res.steps = static_cast<int>(trajectory.size()) - 1;
  // the sum of `runs` chi2(3) variables is chi2(3 runs); the average's band is its quantiles / runs
  res.band_lo = chi2_quantile(0.025, 3 * options.runs) / options.runs;
  res.band_hi = chi2_quantile(0.975, 3 * options.runs) / options.runs;
  const std::size_t cells = static_cast<std::size_t>(res.steps) * res.robots;
  res.mean_nees.assign(cells, 0.0);
  // reduced in run order, so the sums do not depend on the thread count
  double nees_sum = 0, landmark_sum = 0;
  long nees_count = 0, in_bounds = 0, landmark_count = 0;
  Eigen::Vector3d z_sum = Eigen::Vector3d::Zero(), z_sq = Eigen::Vector3d::Zero();
  for (const RunOutcome& run : runs) {
    res.run_nees_mean.push_back(run.nees_count ? run.nees_sum / static_cast<double>(run.nees_count) : 0.0);
    for (std::size_t i = 0; i < cells; ++i) res.mean_nees[i] += run.nees[i];
    nees_sum += run.nees_sum;
    nees_count += run.nees_count;
    in_bounds += run.in_bounds;
    z_sum += run.z_sum;
    z_sq += run.z_sq;
    landmark_sum += run.landmark_nees_sum;
    landmark_count += run.landmark_count;
  }
  long defined = 0, inside = 0, above = 0;
  for (double& v : res.mean_nees) {
    v /= options.runs;  // NaN stays NaN: a step some run could not score is not scored
    if (std::isnan(v)) continue;
    ++defined;
    inside += v >= res.band_lo && v <= res.band_hi;
    above += v > res.band_hi;
  }
  if (defined) {
    res.fraction_in_band = static_cast<double>(inside) / static_cast<double>(defined);
    res.fraction_above_band = static_cast<double>(above) / static_cast<double>(defined);
    res.fraction_below_band = 1.0 - res.fraction_in_band - res.fraction_above_band;
  }
  res.nees_mean = nees_count ? nees_sum / static_cast<double>(nees_count) : 0.0;
  res.single_run_in_bounds = nees_count ? static_cast<double>(in_bounds) / static_cast<double>(nees_count) : 0.0;
  if (nees_count) {
    res.normalised_error_mean = z_sum / static_cast<double>(nees_count);
    res.normalised_error_rms = (z_sq / static_cast<double>(nees_count)).cwiseSqrt();
  }
  res.landmark_nees_mean = landmark_count ? landmark_sum / static_cast<double>(landmark_count) : 0.0;
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace explora

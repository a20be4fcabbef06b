// The joint EKF back end `ekf` through the public SlamBackend seam:
//  - BM_EkfStep/M/N/assoc: one step (prediction of N robots from odometry, then each robot's
//    update with kObservationsPerRobot stereo observations, pixels as the camera reports them)
//    with M landmarks in the state, the other settings the trial defaults; assoc 0 = known ids,
//    1 = nearest neighbour (adds the gated distance table over all landmarks);
//  - BM_BlocksEkf/N: a whole `blocks` trial with --slam ekf and N robots, capped at kBlocksSteps
//    steps; counter sim_x_realtime = simulated seconds per wall second.
// Run: build/bench/ekf_bench  (figures in docs/benchmarks.md, section SLAM)
#include <benchmark/benchmark.h>

#include <cmath>

#include "explora/config.h"
#include "explora/slam.h"
#include "explora/slam/ekf.h"
#include "explora/stereo_camera.h"
#include "explora/trial.h"

namespace {

using namespace explora;

constexpr int kObservationsPerRobot = 10;  // a stereo camera sees about this many at a time
constexpr int kBlocksSteps = 600;          // 300 s simulated at 0.5 s

// M landmarks on arcs in front of the team, all mapped by a first step that sees them all
struct EkfScene {
  std::unique_ptr<SlamBackend> slam;
  CameraConfig camera;
  std::vector<Pose2> truth;
  std::vector<Eigen::Vector3d> landmarks;
  int robots = 0;
  int step = 0;

  EkfScene(int m, int n, const std::string& association) : robots(n) {
    TrialConfig config;
    config.robots = n;
    config.slam.backend = "ekf";
    config.slam.settings<EkfConfig>().association = association;
    config.slam.settings<EkfConfig>().max_landmarks = std::max(m, 1000);
    // the arcs reach 12 m; the trial default starts no landmark deeper than 3 m
    config.slam.settings<EkfConfig>().new_landmark_max_depth = 0.0;
    camera = config.camera;
    slam = make_slam_backend(config);
    for (int r = 0; r < n; ++r) truth.push_back({-0.3 * r, 0.1 * r, 0.05 * r});
    for (int i = 0; i < m; ++i) {
      // arcs of 100 within +-0.5 rad of the x axis, 1 m apart, so that every camera sees every
      // landmark and they stay apart for nearest neighbour
      const double a = -0.5 + 1.0 * (i % 100) / 99.0, radius = 3.0 + 1.0 * (i / 100);
      landmarks.emplace_back(radius * std::cos(a), radius * std::sin(a), 0.3 + 0.01 * (i % 7));
    }
    slam->initialize(truth);
    SlamStepInput first = input({});
    first.observations[0].clear();
    for (int i = 0; i < m; ++i) first.observations[0].push_back(observe(0, i));
    slam->step(first);
  }

  // the exact pixels of landmark i in robot r's camera, and what the camera derives from them
  StereoObservation observe(int r, int i) const {
    const Pose2& p = truth[r];
    const Eigen::Vector3d d = landmarks[i] - Eigen::Vector3d(p.x, p.y, 0.0);
    const double c = std::cos(p.theta), s = std::sin(p.theta);
    const Eigen::Vector3d offset(camera.offset_x, camera.offset_y, camera.offset_z);
    const Eigen::Vector3d in_camera = Eigen::Vector3d(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z()) - offset;
    StereoObservation o;
    o.landmark_id = i;
    o.pixel = stereo_project(in_camera, camera);
    o.point = stereo_back_project(o.pixel, camera) + offset;
    o.covariance = stereo_covariance(o.pixel, camera);
    return o;
  }

  // every robot turns on the spot by 0.01 rad, back and forth, then sees kObservationsPerRobot landmarks
  SlamStepInput input(const std::vector<int>& seen) {
    SlamStepInput in;
    in.step = ++step;
    const double turn = step % 2 ? 0.01 : -0.01;
    in.odometry.assign(robots, OdometryIncrement{turn, 0.0, 0.0});
    in.observations.resize(robots);
    for (int r = 0; r < robots; ++r) {
      truth[r].theta = wrap_angle(truth[r].theta + turn);
      for (int i : seen) in.observations[r].push_back(observe(r, i));
    }
    return in;
  }
};

void BM_EkfStep(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0)), n = static_cast<int>(state.range(1));
  EkfScene scene(m, n, state.range(2) ? "nn" : "known");
  std::vector<int> seen(kObservationsPerRobot);
  long k = 0;
  for (auto _ : state) {
    state.PauseTiming();
    for (int i = 0; i < kObservationsPerRobot; ++i) seen[i] = static_cast<int>((k * 7 + i * 13) % m);
    ++k;
    SlamStepInput in = scene.input(seen);
    state.ResumeTiming();
    scene.slam->step(in);
    benchmark::DoNotOptimize(scene.slam->estimate().poses.data());
  }
  state.counters["landmarks"] = static_cast<double>(scene.slam->estimate().landmarks.size());
  state.counters["matched"] = scene.slam->last_step_stats().matched;
}

void BM_BlocksEkf(benchmark::State& state) {
  const Scenario scenario = load_scenario("blocks");
  TrialConfig config;
  apply_scenario_defaults(config, scenario);
  config.robots = static_cast<int>(state.range(0));
  config.seed = 1;
  config.slam.backend = "ekf";
  config.simulation.max_steps = kBlocksSteps;
  double simulated = 0, steps = 0, landmarks = 0, rms = 0;
  for (auto _ : state) {
    const TrialResult r = run_trial(scenario, config, nullptr);
    simulated += r.metrics.exploration_time_s;
    steps += r.metrics.steps;
    landmarks = r.metrics.landmarks_mapped;
    rms = r.metrics.map_error_rms_m;
  }
  state.counters["sim_x_realtime"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["landmarks"] = landmarks;
  state.counters["map_rms_m"] = rms;
}

void step_args(benchmark::internal::Benchmark* b) {
  for (int assoc : {0, 1})
    for (int n : {1, 5})
      for (int m : {100, 300, 600, 1000}) b->Args({m, n, assoc});
}

BENCHMARK(BM_EkfStep)->Apply(step_args)->Unit(benchmark::kMicrosecond)->ArgNames({"M", "N", "nn"});
BENCHMARK(BM_BlocksEkf)->Arg(1)->Arg(5)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();

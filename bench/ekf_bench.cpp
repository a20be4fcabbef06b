// The joint EKF back end `ekf` through the public SlamBackend seam:
//  - BM_EkfStep/M/N/assoc: one step (prediction of N robots from odometry, then each robot's
//    update with kObservationsPerRobot stereo observations as the camera reports them, stereo_scene.h)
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
#include "explora/trial.h"
#include "stereo_scene.h"

namespace {

using namespace explora;

constexpr int kObservationsPerRobot = 10;  // a stereo camera sees about this many at a time
constexpr int kBlocksSteps = 600;          // 300 s simulated at 0.5 s

void BM_EkfStep(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0)), n = static_cast<int>(state.range(1));
  TrialConfig config;
  config.robots = n;
  config.slam.backend = "ekf";
  EkfConfig& ekf = config.slam.settings<EkfConfig>();
  ekf.association = state.range(2) ? "nn" : "known";
  ekf.max_landmarks = std::max(m, 1000);
  ekf.new_landmark_max_depth = 0.0;  // the arcs reach 12 m; the trial default starts none deeper than 3 m
  bench::StereoScene scene(m, n, config.camera);
  const std::unique_ptr<SlamBackend> slam = make_slam_backend(config);
  slam->initialize(scene.truth());
  slam->step(scene.first_step());
  std::vector<int> seen(kObservationsPerRobot);
  long k = 0;
  for (auto _ : state) {
    state.PauseTiming();
    for (int i = 0; i < kObservationsPerRobot; ++i) seen[i] = static_cast<int>((k * 7 + i * 13) % m);
    ++k;
    SlamStepInput in = scene.step(seen);
    state.ResumeTiming();
    slam->step(in);
    benchmark::DoNotOptimize(slam->estimate().poses.data());
  }
  state.counters["landmarks"] = static_cast<double>(slam->estimate().landmarks.size());
  state.counters["matched"] = slam->last_step_stats().matched;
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

// The particle-filter back end `pf` through the public SlamBackend seam:
//  - BM_PfStep/P/M/N/ml: one step (prediction of N robots from odometry, then each robot's
//    FastSLAM 2.0 update with kObservationsPerRobot stereo observations (stereo_scene.h), then resampling when the
//    effective sample size is low) with P particles and M landmarks in every map; ml 0 = known
//    ids, 1 = maximum likelihood per particle; counters: bytes per particle (distinct map blocks
//    shared out), sim_x_realtime at 0.5 s per step;
//  - BM_BlocksPf/N: a whole `blocks` trial with --slam pf and N robots, capped at kBlocksSteps
//    steps; counter sim_x_realtime = simulated seconds per wall second.
// Run: build/bench/pf_bench  (figures in docs/benchmarks.md, section "Particle filter (issue 4)")
#include <benchmark/benchmark.h>

#include <cmath>

#include "explora/config.h"
#include "explora/slam.h"
#include "explora/slam/pf.h"
#include "explora/trial.h"
#include "slam/fastslam.h"
#include "stereo_scene.h"

namespace {

using namespace explora;

constexpr int kObservationsPerRobot = 10;  // a stereo camera sees about this many at a time
constexpr int kBlocksSteps = 600;          // 300 s simulated at 0.5 s
constexpr double kDt = 0.5;                // s per step

void BM_PfStep(benchmark::State& state) {
  const int p = static_cast<int>(state.range(0)), m = static_cast<int>(state.range(1)),
            n = static_cast<int>(state.range(2));
  TrialConfig config;
  config.robots = n;
  config.seed = 1;
  config.slam.backend = "pf";
  config.slam.settings<PfConfig>().particles = p;
  config.slam.settings<PfConfig>().association = state.range(3) ? "ml" : "known";
  bench::StereoScene scene(m, n, config.camera);
  const std::unique_ptr<SlamBackend> slam = make_slam_backend(config);
  slam->initialize(scene.truth());
  slam->step(scene.first_step());
  std::vector<int> seen(kObservationsPerRobot);
  long k = 0;
  double steps = 0;
  for (auto _ : state) {
    state.PauseTiming();
    for (int i = 0; i < kObservationsPerRobot; ++i) seen[i] = static_cast<int>((k * 7 + i * 13) % m);
    ++k;
    SlamStepInput in = scene.step(seen);
    state.ResumeTiming();
    slam->step(in);
    benchmark::DoNotOptimize(slam->estimate().poses.data());
    ++steps;
  }
  const auto& filter = dynamic_cast<const PfSlam&>(*slam).filter();
  state.counters["landmarks"] = static_cast<double>(slam->estimate().landmarks.size());
  state.counters["matched"] = slam->last_step_stats().matched;
  state.counters["bytes_per_particle"] = static_cast<double>(filter.memory_bytes()) / p;
  state.counters["resamplings"] = filter.resamplings();
  state.counters["sim_x_realtime"] = benchmark::Counter(steps * kDt, benchmark::Counter::kIsRate);
}

void BM_BlocksPf(benchmark::State& state) {
  const Scenario scenario = load_scenario("blocks");
  TrialConfig config;
  apply_scenario_defaults(config, scenario);
  config.robots = static_cast<int>(state.range(0));
  config.seed = 1;
  config.slam.backend = "pf";
  config.simulation.max_steps = kBlocksSteps;
  double simulated = 0, steps = 0, landmarks = 0, rms = 0, ate = 0;
  for (auto _ : state) {
    const TrialResult r = run_trial(scenario, config, nullptr);
    simulated += r.metrics.exploration_time_s;
    steps += r.metrics.steps;
    landmarks = r.metrics.landmarks_mapped;
    rms = r.metrics.map_error_rms_m;
    ate = r.metrics.ate_rms_m;
  }
  state.counters["sim_x_realtime"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["landmarks"] = landmarks;
  state.counters["map_rms_m"] = rms;
  state.counters["ate_m"] = ate;
}

void step_args(benchmark::internal::Benchmark* b) {
  for (int ml : {0, 1})
    for (int p : {50, 100, 500})
      for (int m : {100, 300, 600}) b->Args({p, m, 5, ml});
}

BENCHMARK(BM_PfStep)->Apply(step_args)->Unit(benchmark::kMicrosecond)->ArgNames({"P", "M", "N", "ml"});
BENCHMARK(BM_BlocksPf)->Arg(1)->Arg(5)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();

// The particle-filter back end `pf` through the public SlamBackend seam:
//  - BM_PfStep/P/M/N/ml: one step (prediction of N robots from odometry, then each robot's
//    FastSLAM 2.0 update with kObservationsPerRobot stereo points, then resampling when the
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

namespace {

using namespace explora;

constexpr int kObservationsPerRobot = 10;  // a stereo camera sees about this many at a time
constexpr int kBlocksSteps = 600;          // 300 s simulated at 0.5 s
constexpr double kDt = 0.5;                // s per step

// the EKF benchmark's scene: M landmarks on rings around the team, all mapped by a first step
struct PfScene {
  std::unique_ptr<SlamBackend> slam;
  std::vector<Pose2> truth;
  std::vector<Eigen::Vector3d> landmarks;
  int robots = 0;
  int step = 0;

  PfScene(int particles, int m, int n, const std::string& association) : robots(n) {
    TrialConfig config;
    config.robots = n;
    config.seed = 1;
    config.slam.backend = "pf";
    config.slam.settings<PfConfig>().particles = particles;
    config.slam.settings<PfConfig>().association = association;
    slam = make_slam_backend(config);
    for (int r = 0; r < n; ++r) truth.push_back({0.3 * r, 0.0, 0.4 * r});
    for (int i = 0; i < m; ++i) {
      const double a = 2.0 * M_PI * i / std::min(m, 100), radius = 4.0 + 1.5 * (i / 100);
      landmarks.emplace_back(radius * std::cos(a), radius * std::sin(a), 1.0 + 0.01 * (i % 7));
    }
    slam->initialize(truth);
    SlamStepInput first = input({});
    first.observations[0].clear();
    for (int i = 0; i < m; ++i) first.observations[0].push_back(observe(0, i));
    slam->step(first);
  }

  StereoObservation observe(int r, int i) const {
    const Pose2& p = truth[r];
    const Eigen::Vector3d d = landmarks[i] - Eigen::Vector3d(p.x, p.y, 0.0);
    const double c = std::cos(p.theta), s = std::sin(p.theta);
    StereoObservation o;
    o.landmark_id = i;
    o.point = {c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z()};
    o.covariance = Eigen::Vector3d(0.02, 0.005, 0.005).asDiagonal();
    return o;
  }

  SlamStepInput input(const std::vector<int>& seen) {
    SlamStepInput in;
    in.step = ++step;
    in.odometry.assign(robots, OdometryIncrement{0.01, 0.0, 0.0});
    in.observations.resize(robots);
    for (int r = 0; r < robots; ++r) {
      truth[r].theta = wrap_angle(truth[r].theta + 0.01);
      for (int i : seen) in.observations[r].push_back(observe(r, i));
    }
    return in;
  }
};

void BM_PfStep(benchmark::State& state) {
  const int p = static_cast<int>(state.range(0)), m = static_cast<int>(state.range(1)),
            n = static_cast<int>(state.range(2));
  PfScene scene(p, m, n, state.range(3) ? "ml" : "known");
  std::vector<int> seen(kObservationsPerRobot);
  long k = 0;
  double steps = 0;
  for (auto _ : state) {
    state.PauseTiming();
    for (int i = 0; i < kObservationsPerRobot; ++i) seen[i] = static_cast<int>((k * 7 + i * 13) % m);
    ++k;
    SlamStepInput in = scene.input(seen);
    state.ResumeTiming();
    scene.slam->step(in);
    benchmark::DoNotOptimize(scene.slam->estimate().poses.data());
    ++steps;
  }
  const auto& filter = dynamic_cast<const PfSlam&>(*scene.slam).filter();
  state.counters["landmarks"] = static_cast<double>(scene.slam->estimate().landmarks.size());
  state.counters["matched"] = scene.slam->last_step_stats().matched;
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

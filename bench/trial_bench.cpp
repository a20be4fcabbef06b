// Full trials with ground-truth localisation, with and without recording: `blocks` (1 and 5
// robots), and issue 18's whole Willow floor with 10 robots on 1 and 2 threads (about 12 s each).
// Counters: sim_x_realtime = simulated seconds per wall second; steps_per_s.
// Run: build/bench/trial_bench  (see docs/benchmarks.md for recorded figures)
#include <benchmark/benchmark.h>

#include <filesystem>

#include "explora/store.h"
#include "explora/trial.h"
#include "explora/trial_choices.h"

namespace {

using namespace explora;

void run_trials(benchmark::State& state, const Scenario& scenario, const TrialConfig& config, bool record,
                const ResourceLimits& limits = {}) {
  const auto db = std::filesystem::temp_directory_path() / "explora_trial_bench.db";
  double simulated = 0, steps = 0, explored = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove(db);
    std::filesystem::remove(db.string() + "-wal");
    std::filesystem::remove(db.string() + "-shm");
    std::unique_ptr<Store> store = record ? Store::open(db.string(), OpenMode::kReadWrite) : nullptr;
    std::unique_ptr<TrialRecorder> recorder = record ? store->make_recorder() : nullptr;
    state.ResumeTiming();
    const TrialResult r = run_trial(scenario, config, recorder.get(), limits);
    simulated += r.metrics.exploration_time_s;
    steps += r.metrics.steps;
    explored = r.metrics.explored_fraction;
  }
  state.counters["sim_x_realtime"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["explored"] = explored;
  state.counters["sim_s"] = simulated / static_cast<double>(state.iterations());
}

void run_blocks(benchmark::State& state, bool record) {
  const Scenario scenario = load_scenario("blocks");
  TrialConfig config;
  config.robots = static_cast<int>(state.range(0));
  config.seed = 1;
  run_trials(state, scenario, config, record);
}

void BM_BlocksNoRecording(benchmark::State& state) { run_blocks(state, false); }
void BM_BlocksRecording(benchmark::State& state) { run_blocks(state, true); }

BENCHMARK(BM_BlocksNoRecording)->Arg(1)->Arg(5)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_BlocksRecording)->Arg(1)->Arg(5)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// `explora run scenarios/maps/willow_garage_full.yaml --robots 10 --planner nearest-frontier
// --slam none --seed 1 --threads T`, argument: (threads, recording)
void BM_Willow10Robots(benchmark::State& state) {
  const Scenario scenario = load_scenario(EXPLORA_SOURCE_DIR "/scenarios/maps/willow_garage_full.yaml");
  TrialChoices choices;  // as the command line builds it (the scenario's defaults applied)
  choices.planner = "nearest-frontier";
  choices.robots = 10;
  choices.slam = "none";
  choices.seed = 1;
  const TrialConfig config = build_trial_config(scenario, choices);
  ResourceLimits limits;
  limits.threads = static_cast<int>(state.range(0));
  run_trials(state, scenario, config, state.range(1) != 0, limits);
}

BENCHMARK(BM_Willow10Robots)->Args({1, 0})->Args({2, 0})->Args({1, 1})->Args({2, 1})->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

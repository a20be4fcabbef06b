// Full trials on `blocks` with ground-truth localisation, with and without recording.
// Counters: sim_x_realtime = simulated seconds per wall second; steps_per_s.
// Run: build/bench/trial_bench  (see docs/benchmarks.md for recorded figures)
#include <benchmark/benchmark.h>

#include <filesystem>

#include "explora/store.h"
#include "explora/trial.h"

namespace {

using namespace explora;

void run_blocks(benchmark::State& state, bool record) {
  const Scenario scenario = load_scenario("blocks");
  TrialConfig config;
  config.robots = static_cast<int>(state.range(0));
  config.seed = 1;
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
    const TrialResult r = run_trial(scenario, config, recorder.get());
    simulated += r.metrics.exploration_time_s;
    steps += r.metrics.steps;
    explored = r.metrics.explored_fraction;
  }
  state.counters["sim_x_realtime"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["explored"] = explored;
  state.counters["sim_s"] = simulated / static_cast<double>(state.iterations());
}

void BM_BlocksNoRecording(benchmark::State& state) { run_blocks(state, false); }
void BM_BlocksRecording(benchmark::State& state) { run_blocks(state, true); }

BENCHMARK(BM_BlocksNoRecording)->Arg(1)->Arg(5)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_BlocksRecording)->Arg(1)->Arg(5)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();

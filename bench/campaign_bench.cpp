// A campaign on `blocks` (nearest frontier, slam none, 1 and 2 robots, 4 seeds, a 400-step cap)
// run into a fresh store with 1 and 2 worker threads, recording every step.
// Counters: trials_per_min; speedup = trials per minute over those of jobs:1 (on the jobs:2 row).
// Run: build/bench/campaign_bench  (see docs/benchmarks.md, "Campaigns", for recorded figures)
#include <benchmark/benchmark.h>

#include <filesystem>

#include "explora/campaign.h"

namespace {

using namespace explora;

constexpr const char* kCampaign = R"(name: bench
scenarios: [blocks]
planners: [nearest-frontier]
slam: [none]
robots: [1, 2]
seeds: {count: 4}
sweep: {simulation.max_steps: [400]}
)";

double g_one_job_rate = 0;  // trials per minute of jobs:1, for the speed-up of later rows

void BM_CampaignBlocks(benchmark::State& state) {
  const int jobs = static_cast<int>(state.range(0));
  const std::vector<TrialSpec> specs = expand_campaign(parse_campaign(kCampaign, "<bench>", ""));
  const auto db = std::filesystem::temp_directory_path() / "explora_campaign_bench.db";
  double trials = 0;
  double seconds = 0;
  for (auto _ : state) {
    state.PauseTiming();
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db.string() + suffix);
    CampaignRunOptions o;
    o.db_path = db.string();
    o.jobs = jobs;
    state.ResumeTiming();
    const CampaignRunResult r = run_campaign(specs, o);
    seconds += r.progress.elapsed_s;
    trials += r.progress.finished + r.progress.failed;
    if (!r.complete()) state.SkipWithError("the campaign did not complete");
  }
  const double rate = seconds > 0 ? 60.0 * trials / seconds : 0;
  state.counters["trials_per_min"] = rate;
  if (jobs == 1) g_one_job_rate = rate;
  if (jobs > 1 && g_one_job_rate > 0) state.counters["speedup"] = rate / g_one_job_rate;
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db.string() + suffix);
}

BENCHMARK(BM_CampaignBlocks)->ArgName("jobs")->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(2)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

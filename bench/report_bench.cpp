// Report speed: a report over 1000 recorded trials (goal <= 30 s): aggregation, statistics,
// charts, HTML, PDF and JSON, with thumbnails and the video of the few representative trials.
// The trials are synthetic (written through the recorder with a few team and robot steps each)
// so that the benchmark measures the report, not the simulator.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <filesystem>
#include <fmt/format.h>

#include "explora/config.h"
#include "explora/report/report.h"
#include "explora/rng.h"
#include "explora/scenario.h"
#include "explora/store.h"

namespace {

using namespace explora;
namespace fs = std::filesystem;

constexpr int kTrials = 1000;
constexpr int kSteps = 8;  // team steps per trial

struct Campaign {
  fs::path dir;
  std::string db;
};

const Campaign& campaign() {
  static const Campaign c = [] {
    Campaign x;
    x.dir = fs::temp_directory_path() / ("explora_report_bench_" + std::to_string(::getpid()));
    fs::create_directories(x.dir);
    x.db = (x.dir / "campaign.db").string();
    static const fs::path cleanup = x.dir;
    std::atexit([] { fs::remove_all(cleanup); });
    const Scenario scenario = load_scenario("small");
    const std::vector<std::string> planners = {"nearest-frontier", "market", "cost-utility", "coordinated", "hybrid"};
    const std::vector<std::string> slams = {"none", "ekf"};
    auto store = Store::open(x.db, OpenMode::kReadWrite);
    Rng rng(42);
    for (int i = 0; i < kTrials; ++i) {
      const std::string& planner = planners[static_cast<std::size_t>(i) % planners.size()];
      const std::string& slam = slams[static_cast<std::size_t>(i / 5) % slams.size()];
      const int robots = 1 + (i / 10) % 4;
      TrialConfig config;
      apply_scenario_defaults(config, scenario);
      config.robots = robots;
      config.seed = static_cast<std::uint64_t>(i);
      TrialInfo info;
      info.trial_id = fmt::format("{:016x}", 0xbe00000000000000ULL + static_cast<unsigned>(i));
      info.scenario_name = scenario.name;
      info.scenario_hash = "0000000000000000";
      info.scenario_content = scenario.content;
      info.planner = planner;
      info.slam = slam;
      info.robots = robots;
      info.seed = config.seed;
      info.config_json = config_to_json(config).dump();
      for (int r = 0; r < robots; ++r) info.start_poses.push_back({1.0 + r, 1.0, 0.0});
      auto rec = store->make_recorder();
      rec->begin(info);
      const double time = (400.0 + 40.0 * static_cast<double>(i % planners.size())) / robots + rng.normal(0, 30);
      for (int k = 0; k < kSteps; ++k) {
        StepRecord s;
        s.team.step = k;
        s.team.time = time * (k + 1) / kSteps;
        s.team.explored_fraction = std::min(1.0, 0.3 + 0.7 * (k + 1) / kSteps);
        for (int r = 0; r < robots; ++r) {
          RobotStepRecord robot;
          robot.true_pose = {1.0 + r + 0.3 * k, 1.0 + 0.2 * k, 0.0};
          robot.estimated_pose = robot.true_pose;
          s.robots.push_back(robot);
        }
        rec->record_step(s);
      }
      TrialResult result;
      result.status = "finished";
      result.termination = "done";
      result.metrics.exploration_time_s = time;
      result.metrics.steps = kSteps;
      result.metrics.explored_fraction = 1.0;
      result.metrics.occupancy_accuracy = 0.97 + 0.01 * rng.uniform();
      result.metrics.path_length_total_m = 30.0 * robots + rng.uniform(0, 5);
      if (slam != "none") {
        result.metrics.map_error_rms_m = 0.1 + 0.02 * robots + 0.01 * rng.normal();
        result.metrics.map_error_mean_m = result.metrics.map_error_rms_m * 0.8;
        result.metrics.map_error_mrxt = std::sqrt(result.metrics.map_error_mean_m);
        result.metrics.ate_rms_m = 0.05 + 0.01 * rng.uniform();
      }
      rec->finish(result);
    }
    return x;
  }();
  return c;
}

void BM_ReportAggregateOnly(benchmark::State& state) {
  const Campaign& c = campaign();
  for (auto _ : state) {
    report::ReportOptions options;
    options.databases = {c.db};
    const report::Report r = report::build_report(options);
    benchmark::DoNotOptimize(r.groups.size());
    state.counters["trials"] = static_cast<double>(r.data.trials.size());
    state.counters["comparisons"] = static_cast<double>(r.comparisons.size());
  }
}
BENCHMARK(BM_ReportAggregateOnly)->Unit(benchmark::kSecond)->Iterations(1);

void BM_ReportFull1000Trials(benchmark::State& state) {
  const Campaign& c = campaign();
  for (auto _ : state) {
    report::ReportOptions options;
    options.databases = {c.db};
    report::Report r = report::build_report(options);
    const report::ReportFiles files = report::write_report(r, (c.dir / "out").string());
    state.counters["trials"] = static_cast<double>(r.data.trials.size());
    state.counters["charts"] = static_cast<double>(r.figures.size());
    state.counters["pdf_pages"] = static_cast<double>(r.pdf_pages.size());
    state.counters["assets"] = static_cast<double>(files.assets.size());
  }
}
BENCHMARK(BM_ReportFull1000Trials)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();

// explora run SCENARIO [--planner NAME] [--robots N] [--slam NAME] [--seed S] [--config FILE]
//             [--set key=value]... [--db FILE] [--threads N] [--json]
#include <fmt/format.h>

#include <cmath>
#include <iostream>

#include "commands.h"
#include "trial_options.h"
#include "explora/config.h"
#include "explora/error.h"
#include "explora/scenario.h"
#include "explora/recorded_trial.h"

namespace explora::cli {
namespace {

struct RunOptions {
  std::string scenario;
  TrialOptions trial;
  std::string db = "explora.db";
  bool json = false;
  ResourceLimits limits{.threads = 0, .thread_share = {}};  // a single run may use every core
};

std::string number(double v, const char* format = "{:.3f}") { return std::isfinite(v) ? fmt::format(fmt::runtime(format), v) : "-"; }

void print_summary(const TrialInfo& info, const TrialResult& result, const std::string& db, bool from_store) {
  const TrialMetrics& m = result.metrics;
  std::cout << fmt::format("trial {}  ({}{})\n", info.trial_id, db, from_store ? ", already recorded" : "");
  std::cout << fmt::format("  scenario        {}\n", info.scenario_name);
  std::cout << fmt::format("  planner         {}   slam {}   robots {}   seed {}\n", info.planner, info.slam, info.robots, info.seed);
  std::cout << fmt::format("  status          {} ({}: {})\n", result.status, result.termination, result.reason);
  std::cout << fmt::format("  exploration     {:.1f} s simulated, {} steps\n", m.exploration_time_s, m.steps);
  std::cout << fmt::format("  explored        {:.1f} % of the reachable free space\n", 100.0 * m.explored_fraction);
  std::cout << fmt::format("  grid accuracy   {:.1f} % of known cells\n", 100.0 * m.occupancy_accuracy);
  std::cout << fmt::format("  path length     {:.1f} m in all, collisions {}\n", m.path_length_total_m, m.collisions);
  if (info.slam != "none")
    std::cout << fmt::format("  map error       rms {} m, mean {} m, mrxt {}; ATE rms {} m; landmarks {}\n",
                             number(m.map_error_rms_m), number(m.map_error_mean_m), number(m.map_error_mrxt),
                             number(m.ate_rms_m), m.landmarks_mapped);
  if (info.slam != "none")
    std::cout << fmt::format("  consistency     pose NEES mean {} (3 when consistent), {} of robot-steps in the 95 % bounds; "
                             "association precision {}, recall {}\n",
                             number(m.nees_mean), number(m.nees_in_bounds_fraction), number(m.association_precision),
                             number(m.association_recall));
}

int run(const RunOptions& o) {
  const Scenario scenario = load_scenario(o.scenario);
  const TrialConfig config = o.trial.build(scenario);
  const RecordedRun recorded = run_recorded_trial(scenario, config, o.db, o.limits);
  if (recorded.already_recorded) warn_if_recorded_by_another_build(recorded.info.trial_id, recorded.recorded_by, o.db);
  const TrialResult& result = recorded.result;
  if (result.metrics.landmarks_rejected_full > 0)
    std::cerr << fmt::format("warning: the map was full: {} new landmarks were refused (slam.{}.max_landmarks)\n",
                             result.metrics.landmarks_rejected_full, recorded.info.slam);
  if (o.json) std::cout << recorded.to_json().dump() << "\n";
  else print_summary(recorded.info, result, o.db, recorded.already_recorded);
  return result.status == "finished" ? 0 : 1;
}

}  // namespace

Action add_run_command(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "run one trial and record every step in the database");
  cmd->add_option("scenario", o->scenario, "scenario file, or the name of a bundled scenario")->required();
  o->trial.add_to(cmd);
  cmd->add_option("--db", o->db, "SQLite database to record into")->capture_default_str();
  cmd->add_option("--memory-budget", o->limits.memory_budget_mb, "MiB the trial may use; a larger one is refused before it starts")
      ->capture_default_str();
  cmd->add_option("--threads", o->limits.threads,
                  "threads for the robots' scans, independent goal choices and writing the records, 0 = one per core "
                  "(the same results with any count)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", o->json, "print one JSON object instead of the summary");
  return [o] { return run(*o); };
}

}  // namespace explora::cli

// explora replay mrclam DIR [--slam ekf|pf] [--association known|nn] [--duration S] [--set key=value]...
//                           [--db FILE] [--json]
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "explora/error.h"
#include "explora/mrclam.h"
#include "explora/replay.h"
#include "explora/store.h"

namespace explora::cli {
namespace {

struct ReplayOptions {
  std::string format;
  std::string dir;
  std::string slam;  // empty: the replay default (or --set backend=...)
  std::string association;
  double duration = -1.0;
  std::vector<std::string> sets;
  std::string db = "explora.db";
  bool json = false;
};

std::string number(const nlohmann::ordered_json& j, const char* key, int i = -1) {
  const auto it = j.find(key);
  if (it == j.end()) return "-";
  const nlohmann::ordered_json& v =
      i < 0 ? *it : (it->is_array() && i < static_cast<int>(it->size()) ? (*it)[i] : nlohmann::ordered_json());
  return v.is_number() ? fmt::format("{:.3f}", v.get<double>()) : "-";
}

void print_summary(const TrialInfo& info, const nlohmann::ordered_json& m, const std::string& dir, const std::string& db,
                   bool from_store) {
  std::cout << fmt::format("replay of {} ({}), {} robots, slam {}\n", info.scenario_name, dir, info.robots, info.slam);
  std::cout << fmt::format("trial {}  ({}{})\n", info.trial_id, db, from_store ? ", already recorded" : "");
  std::cout << fmt::format("  status       {} ({}: {})\n", m.value("status", ""), m.value("termination", ""),
                           m.value("reason", ""));
  std::cout << fmt::format("  replayed     {} s, {} recorded steps\n", number(m, "exploration_time_s"),
                           m.value("steps", 0));
  std::cout << fmt::format("  landmarks    {} mapped of {} seen, {} duplicates\n", m.value("landmarks_mapped", 0),
                           m.value("landmarks_seen", 0), m.value("landmark_duplicates", 0));
  std::cout << fmt::format("  map error    rms {} m, mean {} m, max {} m\n", number(m, "map_error_rms_m"),
                           number(m, "map_error_mean_m"), number(m, "map_error_max_m"));
  std::cout << fmt::format("  {:<6} {:>12} {:>16} {:>10}\n", "robot", "ATE " + info.slam + " [m]", "ATE dead r. [m]", "NEES");
  for (int r = 0; r < info.robots; ++r)
    std::cout << fmt::format("  {:<6} {:>12} {:>16} {:>10}\n", r + 1, number(m, "ate_rms_per_robot_m", r),
                             number(m, "dead_reckoning_ate_rms_per_robot_m", r), number(m, "nees_mean_per_robot", r));
  std::cout << fmt::format("  {:<6} {:>12} {:>16} {:>10}\n", "team", number(m, "ate_rms_m"),
                           number(m, "dead_reckoning_ate_rms_m"), number(m, "nees_mean"));
  std::cout << fmt::format("  NEES inside the 95% chi2(3) bounds on {} of the robot-steps; NIS per dof {}\n",
                           number(m, "nees_in_bounds_fraction"), number(m, "nis_mean"));
}

int run(const ReplayOptions& o) {
  if (o.format != "mrclam")
    throw InputError({"command line", 0, 0}, "format", o.format, "must be mrclam (the UTIAS MRCLAM dataset)");
  if (!o.slam.empty() && o.slam != "ekf" && o.slam != "pf")
    throw InputError({"command line", 0, 0}, "--slam", o.slam, "must be ekf or pf (the back ends with a replay)");
  ReplayConfig config;
  if (!o.slam.empty()) config.backend = o.slam;
  if (!o.association.empty()) config.set_association(o.association);
  if (o.duration >= 0.0) config.duration = o.duration;
  for (const auto& s : o.sets) apply_replay_override(config, s);
  validate_replay_config(config);

  const MrclamDataset data = load_mrclam(o.dir);
  const TrialInfo info = mrclam_trial_info(data, config);
  auto store = Store::open(o.db, OpenMode::kReadWrite);
  nlohmann::ordered_json metrics;  // in to_json order, whether run now or read back
  bool from_store = false;
  std::string recorded_by = info.code_version;
  if (store->has_completed_trial(info.trial_id)) {
    // the same data and settings give the same trial (with the same build): read it back
    const StoredTrial stored = *store->trial(info.trial_id);
    warn_if_recorded_by_another_build(stored, o.db);
    recorded_by = stored.code_version;
    metrics = stored.result().to_json();
    from_store = true;
  } else {
    auto recorder = store->make_recorder();
    const ReplayResult result = replay_mrclam(data, config, recorder.get());
    metrics = result.result.to_json();
  }
  if (o.json) {
    nlohmann::ordered_json j;
    j["trial_id"] = info.trial_id;
    j["scenario"] = info.scenario_name;
    j["planner"] = info.planner;
    j["slam"] = info.slam;
    j["robots"] = info.robots;
    j["association"] = config.backend == "pf" ? config.pf.association : config.ekf.association;
    j["db"] = o.db;
    j["already_recorded"] = from_store;
    j["code_version"] = recorded_by;
    for (const auto& [k, v] : metrics.items()) j[k] = v;
    std::cout << j.dump() << "\n";
  } else {
    print_summary(info, metrics, o.dir, o.db, from_store);
  }
  return metrics.value("status", "") == "finished" ? 0 : 1;
}

}  // namespace

Action add_replay_command(CLI::App& app) {
  auto o = std::make_shared<ReplayOptions>();
  CLI::App* cmd = app.add_subcommand("replay", "run a SLAM back end on a recorded dataset and record it as a trial");
  cmd->add_option("format", o->format, "dataset format: mrclam (UTIAS multi-robot dataset)")->required();
  cmd->add_option("dir", o->dir, "dataset directory (RobotN_*.dat, .xz accepted)")->required();
  cmd->add_option("--slam", o->slam, "SLAM back end: ekf (default) or pf");
  cmd->add_option("--association", o->association, "data association: known (barcodes, default) or nn");
  cmd->add_option("--duration", o->duration, "seconds replayed from the start (0 = all)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--set", o->sets, "override one replay field: key=value (docs/replay.md; repeatable)");
  cmd->add_option("--db", o->db, "SQLite database to record into")->capture_default_str();
  cmd->add_flag("--json", o->json, "print one JSON object instead of the summary");
  return [o] { return run(*o); };
}

}  // namespace explora::cli

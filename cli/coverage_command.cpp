// explora coverage DB [--trial ID]... [--json]: what each recorded trial's robots saw of the
// reachable space from their true poses, beside the explored fraction their own grid gives.
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "explora/seen_coverage.h"
#include "explora/store.h"

namespace explora::cli {

namespace {

struct CoverageOptions {
  std::string db;
  std::vector<std::string> trials;
  bool json = false;
};

}  // namespace

Action add_coverage_command(CLI::App& app) {
  auto o = std::make_shared<CoverageOptions>();
  CLI::App* cmd = app.add_subcommand(
      "coverage",
      "what the robots saw from their true poses (noiseless scans drawn at those poses) against the explored "
      "fraction of their own grid: a drifted map loses only the second");
  cmd->add_option("db", o->db, "SQLite database")->required();
  cmd->add_option("--trial", o->trials, "trial id (repeatable; default: every finished trial)");
  cmd->add_flag("--json", o->json, "one JSON object per trial, a line each");
  return [o] {
    auto store = Store::open(o->db, OpenMode::kReadOnly);
    std::vector<StoredTrial> chosen;
    if (o->trials.empty()) {
      for (StoredTrial& t : store->trials())
        if (t.status == "finished") chosen.push_back(std::move(t));
    } else {
      for (const std::string& id : o->trials) {
        std::optional<StoredTrial> t = store->trial(id);
        if (!t) throw InputError({o->db, 0, 0}, "--trial", id, "no such trial in the database");
        chosen.push_back(std::move(*t));
      }
    }
    if (!o->json)
      std::cout << fmt::format("{:<16}  {:<18} {:<17} {:<5} {:>2} {:>5}  {:<9} {:>9} {:>9} {:>9}\n", "trial", "scenario",
                               "planner", "slam", "N", "seed", "end", "explored", "seen", "unmapped");
    for (const StoredTrial& t : chosen) {
      const SeenCoverage c = seen_coverage(*store, t.trial_id);
      const double explored = t.result().metrics.explored_fraction;
      if (o->json) {
        const nlohmann::ordered_json j{{"trial_id", t.trial_id}, {"scenario", t.scenario_name}, {"planner", t.planner},
                                       {"slam", t.slam},         {"robots", t.robots},          {"seed", t.seed},
                                       {"termination", t.termination}, {"explored_fraction", explored},
                                       {"seen_fraction", c.seen_fraction}, {"reachable_cells", c.reachable_cells},
                                       {"poses", c.poses}};
        std::cout << j.dump() << "\n";
      } else {
        std::cout << fmt::format("{:<16}  {:<18} {:<17} {:<5} {:>2} {:>5}  {:<9} {:>8.1f}% {:>8.1f}% {:>8.1f}%\n",
                                 t.trial_id, t.scenario_name, t.planner, t.slam, t.robots, t.seed, t.termination,
                                 100.0 * explored, 100.0 * c.seen_fraction, 100.0 * (c.seen_fraction - explored));
      }
    }
    return 0;
  };
}

}  // namespace explora::cli

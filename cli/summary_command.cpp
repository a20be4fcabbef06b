// explora summary DB: one line per recorded trial, read from the store.
#include <fmt/format.h>

#include <cmath>
#include <iostream>

#include "commands.h"
#include "explora/report/group_summary.h"
#include "explora/store.h"

namespace explora::cli {

Action add_summary_command(CLI::App& app) {
  auto db = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("summary", "print a table of the trials recorded in a database");
  cmd->add_option("db", *db, "SQLite database")->required();
  return [db] {
    auto store = Store::open(*db, OpenMode::kReadOnly);
    const auto trials = store->trials();
    std::cout << fmt::format("{:<16}  {:<10} {:<17} {:<5} {:>2} {:>5}  {:<9} {:<9} {:>9} {:>9} {:>9}\n", "trial", "scenario",
                             "planner", "slam", "N", "seed", "status", "end", "time [s]", "explored", "path [m]");
    int failed = 0;
    for (const auto& t : trials) {
      // a trial still running has no metrics yet: its numbers read as absent (NaN)
      const TrialMetrics m = t.result().metrics;
      const double time = m.exploration_time_s, explored = m.explored_fraction, path = m.path_length_total_m;
      failed += t.status == "failed";
      std::cout << fmt::format("{:<16}  {:<10} {:<17} {:<5} {:>2} {:>5}  {:<9} {:<9} {:>9.1f} {:>8.1f}% {:>9.1f}\n", t.trial_id,
                               t.scenario_name, t.planner, t.slam, t.robots, t.seed, t.status, t.termination, time,
                               100.0 * explored, path);
    }
    std::cout << fmt::format("{} trials, {} failed ({})\n\n", trials.size(), failed, *db);
    std::cout << report::format_group_table(report::summarize_groups(*store));
    return 0;
  };
}

}  // namespace explora::cli

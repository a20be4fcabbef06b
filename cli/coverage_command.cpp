// explora coverage DB [--trial ID]... [--json]: what each recorded trial's robots saw of the
// reachable space from their true poses, beside the explored fraction their own grid gives.
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "explora/seen_coverage.h"
#include "explora/store.h"

namespace explora::cli {

namespace {

struct CoverageOptions {
  std::string db;
  std::vector<std::string> trials;
  int jobs = 0;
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
  cmd->add_option("--jobs", o->jobs, "trials at once, each on its own store connection (default: all cores)")
      ->check(CLI::Range(1, 1024));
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
    // the trials on worker threads, printed in the store's order
    std::vector<SeenCoverage> coverage(chosen.size());
    std::vector<std::exception_ptr> errors(chosen.size());  // each trial's, rethrown as it was
    std::atomic<std::size_t> next{0};
    std::mutex reading;  // read_true_poses parses YAML, which yaml-cpp does on one thread at a time
    const int jobs = std::clamp(o->jobs > 0 ? o->jobs : static_cast<int>(std::thread::hardware_concurrency()), 1,
                                std::max(1, static_cast<int>(chosen.size())));
    std::vector<std::thread> workers;
    for (int w = 0; w < jobs; ++w)
      workers.emplace_back([&] {
        std::unique_ptr<Store> own;
        try {
          own = Store::open(o->db, OpenMode::kReadOnly);
        } catch (...) {
          // the store opened on this thread but not on a worker's: the command fails, naming why
          for (std::size_t i; (i = next++) < chosen.size();) errors[i] = std::current_exception();
        }
        for (std::size_t i; own && (i = next++) < chosen.size();) {
          try {
            std::unique_lock lock(reading);
            const RecordedTruePoses r = read_true_poses(*own, chosen[i].trial_id);
            lock.unlock();
            coverage[i] = seen_coverage(r.scenario, r.config, r.start_poses, r.poses);
          } catch (...) {
            errors[i] = std::current_exception();
          }
        }
      });
    for (std::thread& w : workers) w.join();
    for (const std::exception_ptr& e : errors)
      if (e) std::rethrow_exception(e);  // read_true_poses' errors name the store and the trial
    if (!o->json)
      std::cout << fmt::format("{:<16}  {:<18} {:<17} {:<5} {:>2} {:>5}  {:<9} {:>9} {:>9} {:>9}\n", "trial", "scenario",
                               "planner", "slam", "N", "seed", "end", "explored", "seen", "unmapped");
    for (std::size_t i = 0; i < chosen.size(); ++i) {
      const StoredTrial& t = chosen[i];
      const SeenCoverage& c = coverage[i];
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

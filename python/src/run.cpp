// explora.run() and explora.campaign(): the engine's own paths (run_recorded_trial, run_campaign),
// with the GIL released while C++ works and Ctrl-C stopping them cleanly.
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include "explora/campaign.h"
#include "explora/recorded_trial.h"
#include "explora/scenario.h"
#include "explora/trial_choices.h"
#include "module.h"

namespace explora::python {
namespace {

// the JSON of `explora run --json`; explora/__init__.py wraps it in a Result
std::string run(const std::string& scenario_path, const std::string& planner, int robots, const std::string& slam,
                std::optional<std::uint64_t> seed, const std::string& config_file,
                const std::vector<std::string>& overrides, const std::string& db, double memory_budget_mb) {
  const Scenario scenario = load_scenario(scenario_path);
  TrialChoices choices;
  choices.config_file = config_file;
  choices.planner = planner;
  choices.robots = robots;
  choices.slam = slam;
  choices.seed = seed;
  choices.overrides = overrides;
  const TrialConfig config = build_trial_config(scenario, choices);
  ResourceLimits limits;
  limits.memory_budget_mb = memory_budget_mb;
  limits.validate();
  std::atomic<bool> stop{false};
  RecordedRun out;
  // the store stays as Trial::run leaves a stopped trial: 'running', replaced by the next run
  run_interruptibly([&] { out = run_recorded_trial(scenario, config, db, limits, &stop); }, stop);
  return out.to_json().dump();
}

py::dict campaign(const std::string& file, const std::string& db, int jobs, const std::string& shard_text,
                  double memory_budget_mb) {
  const Campaign parsed = load_campaign(file);
  const Shard shard = shard_text.empty() ? Shard{} : parse_shard(shard_text, "shard");
  const std::vector<TrialSpec> specs = select_shard(expand_campaign(parsed), shard);
  std::atomic<bool> stop{false};
  CampaignRunOptions options;
  options.db_path = db;
  options.jobs = jobs;
  options.limits.memory_budget_mb = memory_budget_mb;
  options.limits.validate();
  // Ctrl-C: no new trial starts, the running ones finish and are kept, then KeyboardInterrupt
  options.stop = &stop;
  CampaignRunResult result;
  run_interruptibly([&] { result = run_campaign(specs, options); }, stop);
  const CampaignProgress& p = result.progress;
  py::dict out;
  out["name"] = parsed.name;
  out["db"] = db;
  out["total"] = p.total;
  out["already_recorded"] = p.already_done;
  out["finished"] = p.finished;
  out["failed"] = p.failed;
  out["errors"] = p.errors;
  out["not_run"] = p.total - p.already_done - p.finished - p.failed - p.errors;
  out["error_messages"] = result.error_messages;
  out["skipped_from_other_code"] = result.skipped_from_other_code;
  out["elapsed_s"] = p.elapsed_s;
  return out;
}

}  // namespace

void bind_run(py::module_& m) {
  m.def("_run", &run, py::arg("scenario"), py::arg("planner"), py::arg("robots"), py::arg("slam"), py::arg("seed"),
        py::arg("config_file"), py::arg("overrides"), py::arg("db"), py::arg("memory_budget_mb"));
  m.def("_campaign", &campaign, py::arg("file"), py::arg("db"), py::arg("jobs"), py::arg("shard"),
        py::arg("memory_budget_mb"));
}

}  // namespace explora::python

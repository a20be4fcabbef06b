#include "explora/recorded_trial.h"

#include <nlohmann/json.hpp>

#include "explora/store.h"

namespace explora {

nlohmann::ordered_json RecordedRun::to_json() const {
  nlohmann::ordered_json j;
  j["trial_id"] = info.trial_id;
  j["scenario"] = info.scenario_name;
  j["planner"] = info.planner;
  j["slam"] = info.slam;
  j["robots"] = info.robots;
  j["seed"] = info.seed;
  j["db"] = db;
  j["already_recorded"] = already_recorded;
  j["code_version"] = recorded_by;
  const nlohmann::ordered_json metrics = result.to_json();  // items() of a temporary would dangle
  for (const auto& [k, v] : metrics.items()) j[k] = v;
  return j;
}

RecordedRun run_recorded_trial(const Scenario& scenario, const TrialConfig& config, const std::string& db,
                               const ResourceLimits& limits, const std::atomic<bool>* stop) {
  auto store = Store::open(db, OpenMode::kReadWrite);
  Trial trial(scenario, config, limits);
  RecordedRun out;
  out.info = trial.info();
  out.db = db;
  out.recorded_by = out.info.code_version;
  if (store->has_completed_trial(out.info.trial_id)) {
    const StoredTrial stored = *store->trial(out.info.trial_id);
    out.result = stored.result();
    out.recorded_by = stored.code_version;
    out.already_recorded = true;
  } else {
    auto recorder = store->make_recorder();
    out.result = trial.run(recorder.get(), stop);
  }
  return out;
}

}  // namespace explora

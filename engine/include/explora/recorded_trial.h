// One trial run into a store, or read back from it when the same trial is already recorded
// there: what `explora run` and the Python module's explora.run() do, and the object both give.
#pragma once

#include <atomic>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "explora/memory_budget.h"
#include "explora/trial.h"

namespace explora {

struct RecordedRun {
  TrialInfo info;
  TrialResult result;         // status "running" when the run was stopped before the end
  std::string db;             // the store's path
  bool already_recorded = false;  // read back, not run
  std::string recorded_by;    // code version of the build that recorded the trial
  /// The object `explora run --json` prints: identity, store, then TrialResult::to_json.
  nlohmann::ordered_json to_json() const;
};

/// Builds the trial (InputError for bad input or a trial over `limits`), then reads it back from
/// the store at `db` when a trial with its id is completed there (a trial is a pure function of
/// its inputs), or runs and records it. `stop` abandons a run as Trial::run describes.
RecordedRun run_recorded_trial(const Scenario& scenario, const TrialConfig& config, const std::string& db,
                               const ResourceLimits& limits = {}, const std::atomic<bool>* stop = nullptr);

}  // namespace explora

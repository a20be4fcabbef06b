// The typed read-back of a stored trial's result and configuration: one parse for every reader
// (cli, report, render, export, the Python module).
#include <nlohmann/json.hpp>

#include "explora/error.h"
#include "explora/store.h"

namespace explora {
namespace {

nlohmann::json parse_column(const StoredTrial& trial, const char* column, const std::string& text) {
  if (text.empty()) return nlohmann::json::object();  // a trial still running has no metrics yet
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError({trial.store_path, 0, 0}, std::string(column) + " of trial " + trial.trial_id, text.substr(0, 40),
                     std::string("must be JSON: ") + e.what());
  }
}

}  // namespace

TrialResult StoredTrial::result() const {
  TrialResult r;
  try {
    r = TrialResult::from_json(parse_column(*this, "metrics_json", metrics_json));
  } catch (const nlohmann::json::exception& e) {
    throw InputError({store_path, 0, 0}, "metrics_json of trial " + trial_id, metrics_json.substr(0, 40),
                     std::string("must be the metrics of a trial: ") + e.what());
  }
  r.status = status;
  r.termination = termination;
  r.reason = reason;
  r.metrics.steps = steps;
  return r;
}

TrialConfig StoredTrial::config() const {
  const nlohmann::json json = parse_column(*this, "config_json", config_json);
  try {
    return config_from_json(json);
  } catch (const nlohmann::json::exception& e) {
    throw InputError({store_path, 0, 0}, "config_json of trial " + trial_id, config_json.substr(0, 40),
                     std::string("must be a configuration: ") + e.what());
  }
}

}  // namespace explora

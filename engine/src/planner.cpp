#include "explora/planner.h"

#include <nlohmann/json.hpp>

#include "explora/config.h"
#include "explora/error.h"
#include "planners/builtin.h"
#include "registry.h"

namespace explora {
namespace {

detail::Registry<PlannerRegistration>& planner_registry() {
  static detail::Registry<PlannerRegistration>* r = [] {
    auto* reg = new detail::Registry<PlannerRegistration>();
    for (auto& b : builtin_planners()) reg->add(std::move(b));
    return reg;
  }();
  return *r;
}

}  // namespace

SettingsList registered_strategy_settings() { return planner_registry().settings(); }

void PlannerConfig::validate(Validator& check) const {
  check.one_of("name", name, planner_registry().names());
  check.gt("replanning_period", replanning_period, 0.0);
  check.ge("cluster_min_size", cluster_min_size, 1);
  check.ge("no_progress_time", no_progress_time, 0.0);
  check.gt("no_progress_distance", no_progress_distance, 0.0);
  check.ge("no_progress_backoff", no_progress_backoff, 0.0);
  check.ge("no_progress_tries", no_progress_tries, 1);
  check.ge("seen_blocked_distance", seen_blocked_distance, 0.0);
  auto pc = check.nested("path_cost");
  path_cost.validate(pc);
  strategies.validate(check);
}

Event make_event(int step, int robot, std::string type, const nlohmann::json& data) {
  return {step, robot, std::move(type), data.dump()};
}

void register_planner(PlannerRegistration registration) {
  planner_registry().add_checked(std::move(registration), detail::own_names(&PlannerConfig::strategies), "planner");
}

std::vector<PlannerRegistration> planners() { return planner_registry().all(); }

std::string planner_source_hash(const std::string& name) {
  const std::optional<PlannerRegistration> r = planner_registry().find(name);
  return r ? r->source_hash : std::string();
}

std::unique_ptr<Planner> make_planner(const TrialConfig& config) {
  const std::optional<PlannerRegistration> r = planner_registry().find(config.planner.name);
  if (!r) {
    std::string names;
    for (const auto& n : planner_registry().names()) names += (names.empty() ? "" : ", ") + n;
    throw InputError({"configuration", 0, 0}, "planner.name", config.planner.name, "must be one of: " + names);
  }
  return r->factory(config);
}

}  // namespace explora

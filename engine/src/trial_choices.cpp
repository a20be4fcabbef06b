#include "explora/trial_choices.h"

#include "text_file.h"

namespace explora {

TrialConfig build_trial_config(const Scenario& scenario, const TrialChoices& choices) {
  TrialConfig config;
  ConfigProvenance provenance;
  apply_scenario_defaults(config, scenario);
  if (!choices.config_file.empty())
    apply_config_yaml(config, read_text_file(choices.config_file), choices.config_file, &provenance);
  if (!choices.planner.empty()) config.planner.name = choices.planner;
  if (choices.robots > 0) config.robots = choices.robots;
  if (!choices.slam.empty()) config.slam.backend = choices.slam;
  if (choices.seed) config.seed = *choices.seed;
  for (const auto& s : choices.overrides) apply_config_override(config, s, &provenance);
  validate_config(config, provenance);
  return config;
}

}  // namespace explora

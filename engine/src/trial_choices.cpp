#include "explora/trial_choices.h"

#include <fstream>
#include <sstream>

#include "explora/error.h"

namespace explora {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "cannot read file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TrialConfig build_trial_config(const Scenario& scenario, const TrialChoices& choices) {
  TrialConfig config;
  ConfigProvenance provenance;
  apply_scenario_defaults(config, scenario);
  if (!choices.config_file.empty())
    apply_config_yaml(config, read_file(choices.config_file), choices.config_file, &provenance);
  if (!choices.planner.empty()) config.planner.name = choices.planner;
  if (choices.robots > 0) config.robots = choices.robots;
  if (!choices.slam.empty()) config.slam.backend = choices.slam;
  if (choices.seed) config.seed = *choices.seed;
  for (const auto& s : choices.overrides) apply_config_override(config, s, &provenance);
  validate_config(config, provenance);
  return config;
}

}  // namespace explora

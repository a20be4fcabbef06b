#include "trial_options.h"

#include <fstream>
#include <sstream>

#include "explora/error.h"

namespace explora::cli {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "cannot read file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

void TrialOptions::add_to(CLI::App* cmd) {
  cmd->add_option("--planner", planner, "exploration strategy (explora list)");
  cmd->add_option("--robots", robots, "team size")->check(CLI::Range(1, 64));
  cmd->add_option("--slam", slam, "SLAM back end (explora list)");
  cmd->add_option("--seed", seed, "root seed of the trial")->each([this](const std::string&) { seed_given = true; });
  cmd->add_option("--config", config_file, "trial configuration YAML");
  cmd->add_option("--set", sets, "override one field: key.path=value (repeatable)");
}

TrialConfig TrialOptions::build(const Scenario& scenario) const {
  TrialConfig config;
  ConfigProvenance provenance;
  apply_scenario_defaults(config, scenario);
  if (!config_file.empty()) apply_config_yaml(config, read_file(config_file), config_file, &provenance);
  if (!planner.empty()) config.planner.name = planner;
  if (robots > 0) config.robots = robots;
  if (!slam.empty()) config.slam.backend = slam;
  if (seed_given) config.seed = seed;
  for (const auto& s : sets) apply_config_override(config, s, &provenance);
  validate_config(config, provenance);
  return config;
}

}  // namespace explora::cli

#include "trial_options.h"

#include "explora/trial_choices.h"

namespace explora::cli {

void TrialOptions::add_to(CLI::App* cmd) {
  cmd->add_option("--planner", planner, "exploration strategy (explora list)");
  cmd->add_option("--robots", robots, "team size")->check(CLI::Range(1, 64));
  cmd->add_option("--slam", slam, "SLAM back end (explora list)");
  cmd->add_option("--seed", seed, "root seed of the trial")->each([this](const std::string&) { seed_given = true; });
  cmd->add_option("--config", config_file, "trial configuration YAML");
  cmd->add_option("--set", sets, "override one field: key.path=value (repeatable)");
}

TrialConfig TrialOptions::build(const Scenario& scenario) const {
  TrialChoices choices;
  choices.config_file = config_file;
  choices.planner = planner;
  choices.robots = robots;
  choices.slam = slam;
  if (seed_given) choices.seed = seed;
  choices.overrides = sets;
  return build_trial_config(scenario, choices);
}

}  // namespace explora::cli

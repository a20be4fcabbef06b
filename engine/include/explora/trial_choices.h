// What a user chooses for one trial beyond the scenario, and the one order in which `explora run`,
// the campaign-free commands and the Python module apply it: the scenario's defaults, the
// configuration file, the planner / robots / slam / seed choices, then each override.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "explora/config.h"
#include "explora/scenario.h"

namespace explora {

struct TrialChoices {
  std::string config_file;              // trial configuration YAML; "" for none
  std::string planner;                  // strategy name; "" keeps the configured one
  int robots = 0;                       // team size; 0 keeps the configured one
  std::string slam;                     // back end; "" keeps the configured one
  std::optional<std::uint64_t> seed;    // root seed; none keeps the configured one
  std::vector<std::string> overrides;   // "key.path=value", value read as YAML
};

/// The validated configuration. Throws InputError naming the file, line, key, value and rule.
TrialConfig build_trial_config(const Scenario& scenario, const TrialChoices& choices);

}  // namespace explora

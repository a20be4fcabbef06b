// The options that choose one trial's configuration (scenario defaults, --config, --planner,
// --robots, --slam, --seed, --set), shared by the commands that build a trial from them.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "explora/config.h"
#include "explora/scenario.h"

namespace explora::cli {

struct TrialOptions {
  std::string planner;
  int robots = 0;
  std::string slam;
  std::uint64_t seed = 0;
  bool seed_given = false;
  std::string config_file;
  std::vector<std::string> sets;

  /// Adds --planner, --robots, --slam, --seed, --config and --set to `cmd`.
  void add_to(CLI::App* cmd);
  /// The scenario's defaults, then the file, the flags and the overrides, validated (InputError
  /// naming the file, line, key, value and rule on bad input).
  TrialConfig build(const Scenario& scenario) const;
};

}  // namespace explora::cli

// The smallest program on explora's API: one trial on a scenario, its headline metrics printed.
//   run_trial [SCENARIO]   (a file, or a bundled name; default "small")
#include <cstdio>

#include "explora/config.h"
#include "explora/scenario.h"
#include "explora/trial.h"

int main(int argc, char** argv) {
  const explora::Scenario scenario = explora::load_scenario(argc > 1 ? argv[1] : "small");
  explora::TrialConfig config;
  explora::apply_scenario_defaults(config, scenario);
  config.robots = 2;
  config.planner.name = "nearest-frontier";
  config.simulation.max_steps = 400;
  const explora::TrialResult result = explora::run_trial(scenario, config);
  std::printf("%s: %s after %d steps, explored %.3f\n", scenario.name.c_str(), result.status.c_str(),
              result.metrics.steps, result.metrics.explored_fraction);
  return result.status == "finished" ? 0 : 1;
}

// Scenario YAML: parse_scenario either returns a scenario or throws InputError (located); a
// scenario that parses is checked against a small memory budget and, when it fits, compiled into
// a World, the first thing every trial does with it.
#include <cstddef>
#include <cstdint>

#include "explora/config.h"
#include "explora/error.h"
#include "explora/memory_budget.h"
#include "explora/scenario.h"
#include "explora/world.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace explora;
  try {
    const Scenario scenario = parse_scenario(fuzz::as_text(data, size), "<fuzz>");
    TrialConfig config;
    apply_scenario_defaults(config, scenario);
    validate_config(config);
    ResourceLimits limits;
    limits.memory_budget_mb = 64;  // keeps the fuzzer's own memory small
    check_memory_budget(scenario, config, limits);
    const World world(scenario, config.grid.resolution, config.grid.margin);
    (void)world.geometry().size();
  } catch (const InputError&) {
  }
  return 0;
}

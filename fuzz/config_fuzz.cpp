// Trial configuration YAML (a --config file or a scenario's defaults): apply_config_yaml then
// validate_config either accept it or throw InputError; an accepted configuration survives the
// JSON round trip the store relies on, unchanged.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "explora/config.h"
#include "explora/error.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace explora;
  TrialConfig config;
  try {
    apply_config_yaml(config, fuzz::as_text(data, size), "<fuzz>");
    validate_config(config);
  } catch (const InputError&) {
    return 0;
  }
  const auto json = config_to_json(config);
  if (config_to_json(config_from_json(json)) != json) std::abort();  // the stored form must read back as written
  return 0;
}

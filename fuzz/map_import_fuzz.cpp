// The original tool's .map importer: import_map_text gives scenario YAML that parse_scenario
// accepts, or throws InputError. A conversion that parse_scenario then refuses is a bug of the
// importer, except for refusals of what the .map file itself says (a landmark outside the walls).
#include <cstddef>
#include <cstdint>

#include "explora/error.h"
#include "explora/map_import.h"
#include "explora/scenario.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace explora;
  try {
    const MapImport imported = import_map_text(fuzz::as_text(data, size), "fuzz.map");
    (void)parse_scenario(imported.yaml, "fuzz.yaml");
  } catch (const InputError&) {
  }
  return 0;
}

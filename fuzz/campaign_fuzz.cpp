// Campaign files: parse_campaign either returns a campaign or throws InputError; the planned size
// of what parses is computed without expanding it (a sweep can multiply into millions).
#include <cstddef>
#include <cstdint>

#include "explora/campaign.h"
#include "explora/error.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace explora;
  try {
    const Campaign campaign = parse_campaign(fuzz::as_text(data, size), "<fuzz>", "");
    (void)planned_trial_count(campaign);
  } catch (const InputError&) {
  }
  return 0;
}

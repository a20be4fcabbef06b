// The database reader on corrupted and truncated files: the bytes are written as a file and
// opened read-only as the report and renderer do, then every trial is read back whole. Any
// std::exception is an acceptable refusal (InputError when opening, a message naming the store
// for a corrupt row); a crash, a sanitizer report or a hang is not.
#include <cstddef>
#include <cstdint>
#include <exception>

#include "explora/store.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace explora;
  const auto path = fuzz::write_scratch("store.db", fuzz::as_text(data, size));
  try {
    const auto store = Store::open(path.string(), OpenMode::kReadOnly);
    for (const StoredTrial& t : store->trials()) {
      (void)store->scenario_content(t.trial_id);
      (void)store->start_poses(t.trial_id);
      (void)store->robot_steps(t.trial_id);
      (void)store->team_steps(t.trial_id);
      (void)store->events(t.trial_id);
      (void)store->grids(t.trial_id);
      (void)store->landmarks(t.trial_id);
      (void)store->content_digest(t.trial_id);
    }
  } catch (const std::exception&) {
  }
  return 0;
}

// Who is recording a 'running' trial. A process that starts a trial writes its owner into the
// row's `reason` (empty until the trial ends, so no schema change); another process that finds
// the row replaces it only where that owner is gone. Without it a second campaign on the same file
// took a live trial for one left by a killed process and deleted it under the first (2026-12-25:
// "FOREIGN KEY constraint failed" in the first, "UNIQUE constraint failed" when both ran it).
#pragma once

#include <optional>
#include <string>

namespace explora::store_internal {

struct RecordingOwner {
  long pid = 0;
  long long start_ticks = 0;  // the process's start (/proc/PID/stat field 22): a reused pid differs
  std::string host;
};

/// This process.
RecordingOwner this_process();
/// As written into `reason`: "recording: pid P on HOST, process start S".
std::string owner_text(const RecordingOwner& owner);
/// nullopt for any other text (an older build's empty reason).
std::optional<RecordingOwner> parse_owner(const std::string& text);
/// Whether the owner is a live process other than this one on this host. On another host it
/// cannot be told; such a trial is taken for one left by a killed process, as before.
bool is_other_live_process(const RecordingOwner& owner);

}  // namespace explora::store_internal

#include "recording_owner.h"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>
#include <unistd.h>

#include <fmt/format.h>

namespace explora::store_internal {

namespace {

// /proc/PID/stat field 22, the start in clock ticks since boot; -1 where there is no such process,
// 0 where /proc cannot say (another system)
long long start_ticks_of(long pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  if (!in) {
    std::ifstream self("/proc/self/stat");
    return self ? -1 : 0;
  }
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto paren = stat.rfind(')');  // the command name may hold spaces and parentheses
  if (paren == std::string::npos) return 0;
  std::istringstream rest(stat.substr(paren + 1));
  std::string field;
  for (int k = 3; k <= 22 && rest >> field; ++k)
    if (k == 22) return std::stoll(field);
  return 0;
}

std::string host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "unknown-host";
  return name;
}

}  // namespace

RecordingOwner this_process() {
  // looked up again after a fork: the child is another process
  static std::mutex mutex;
  static RecordingOwner self;
  const long pid = static_cast<long>(getpid());
  std::lock_guard lock(mutex);
  if (self.pid != pid) self = {pid, start_ticks_of(pid), host_name()};
  return self;
}

std::string owner_text(const RecordingOwner& owner) {
  return fmt::format("recording: pid {} on {}, process start {}", owner.pid, owner.host, owner.start_ticks);
}

std::optional<RecordingOwner> parse_owner(const std::string& text) {
  constexpr const char* kPrefix = "recording: pid ";
  if (text.rfind(kPrefix, 0) != 0) return std::nullopt;
  const auto on = text.find(" on ");
  const auto start = text.rfind(", process start ");
  if (on == std::string::npos || start == std::string::npos || start < on) return std::nullopt;
  try {
    RecordingOwner o;
    o.pid = std::stol(text.substr(std::char_traits<char>::length(kPrefix), on));
    o.host = text.substr(on + 4, start - on - 4);
    o.start_ticks = std::stoll(text.substr(start + 16));
    return o;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

bool is_other_live_process(const RecordingOwner& owner) {
  const RecordingOwner self = this_process();
  if (owner.host != self.host || owner.pid <= 0) return false;
  if (owner.pid == self.pid && owner.start_ticks == self.start_ticks) return false;
  const long long ticks = start_ticks_of(owner.pid);
  if (ticks < 0) return false;  // no such process
  if (ticks > 0) return ticks == owner.start_ticks;
  // no /proc: whether the pid exists at all
  return kill(static_cast<pid_t>(owner.pid), 0) == 0 || errno == EPERM;
}

}  // namespace explora::store_internal

// A trial's content digest: every recorded row but wall-clock times and the code version.
#include <sqlite3.h>

#include <cstring>
#include <fmt/format.h>

#include "explora/rng.h"
#include "store_internal.h"

namespace explora {
namespace {

// the FNV-1a state of a content digest; values are fed in a fixed byte order
struct Digest {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  void bytes(const void* data, std::size_t size) { hash = fnv1a64(data, size, hash); }
  void u64(std::uint64_t value) {
    std::uint8_t le[8];
    for (int i = 0; i < 8; ++i) le[i] = static_cast<std::uint8_t>(value >> (8 * i));
    bytes(le, 8);
  }
  void tag(char c) { bytes(&c, 1); }
  void text(std::string_view s) {
    u64(s.size());
    bytes(s.data(), s.size());
  }
};

}  // namespace

std::string Store::content_digest(const std::string& trial_id) const {
  if (!trial(trial_id)) throw InputError(SourceLocation{impl_->path, 0, 0}, "trial_id", trial_id, "no such trial in the store");
  // every table of the trial in a fixed order; wall-clock times and the code version are left out
  // so that two runs of the same inputs digest equal
  static const std::string kQueries[] = {
      "SELECT trial_id, scenario_name, scenario_hash, scenario_content, planner, slam, robots, seed, config_json, "
      "status, termination, reason, metrics_json, steps FROM trials WHERE trial_id = ?1",
      "SELECT * FROM trial_starts WHERE trial_id = ?1 ORDER BY robot",
      "SELECT * FROM robot_steps WHERE trial_id = ?1 ORDER BY step, robot",
      "SELECT * FROM team_steps WHERE trial_id = ?1 ORDER BY step",
      "SELECT * FROM events WHERE trial_id = ?1 ORDER BY seq",
      "SELECT * FROM grids WHERE trial_id = ?1 ORDER BY step",
      "SELECT * FROM landmarks WHERE trial_id = ?1 ORDER BY landmark_id",
  };
  Digest d;
  for (const std::string& sql : kQueries) {
    sqlite::Statement& s = impl_->db->cached(sql);
    s.bind(1, trial_id);
    const int columns = s.column_count();
    d.tag('T');
    for (int c = 0; c < columns; ++c) d.text(s.column_name(c));
    while (s.step()) {
      d.tag('R');
      for (int c = 0; c < columns; ++c) {
        switch (s.column_type(c)) {
          case SQLITE_INTEGER:
            d.tag('i');
            d.u64(static_cast<std::uint64_t>(s.column_int64(c)));
            break;
          case SQLITE_FLOAT: {
            // by bit pattern: -0.0 and 0.0, or two NaN payloads, are different values here
            const double value = s.column_double(c);
            std::uint64_t bits;
            std::memcpy(&bits, &value, sizeof bits);
            d.tag('f');
            d.u64(bits);
            break;
          }
          case SQLITE_TEXT:
            d.tag('s');
            d.text(s.column_bytes(c));
            break;
          case SQLITE_BLOB:
            d.tag('b');
            d.text(s.column_bytes(c));
            break;
          default:
            d.tag('n');
            break;
        }
      }
    }
  }
  return fmt::format("{:016x}", d.hash);
}

}  // namespace explora

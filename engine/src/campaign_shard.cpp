// Shards: the fixed slice of a campaign one process runs (spec index mod N == i), from the command
// line or from a Slurm array task's environment.
#include <cassert>
#include <cstdlib>
#include <stdexcept>

#include "explora/campaign.h"

namespace explora {

Shard parse_shard(const std::string& text, const std::string& source) {
  const auto slash = text.find('/');
  const char* rule = "must read i/N with 0 <= i < N (0-based shard index, shard count)";
  if (slash == std::string::npos) throw InputError({source, 0, 0}, "shard", text, rule);
  Shard s;
  try {
    std::size_t used_i = 0, used_n = 0;
    const std::string i = text.substr(0, slash), n = text.substr(slash + 1);
    s.index = std::stoi(i, &used_i);
    s.count = std::stoi(n, &used_n);
    if (used_i != i.size() || used_n != n.size()) throw std::invalid_argument("trailing text");
  } catch (const std::logic_error&) {
    throw InputError({source, 0, 0}, "shard", text, rule);
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count) throw InputError({source, 0, 0}, "shard", text, rule);
  return s;
}

std::optional<Shard> shard_from_environment() {
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  if (!id || !count) return std::nullopt;
  return parse_shard(std::string(id) + "/" + count, "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT");
}

std::vector<TrialSpec> select_shard(const std::vector<TrialSpec>& specs, Shard shard) {
  assert(shard.count >= 1 && shard.index >= 0 && shard.index < shard.count);
  std::vector<TrialSpec> out;
  for (const TrialSpec& s : specs)
    if (s.index % shard.count == shard.index) out.push_back(s);
  return out;
}

}  // namespace explora

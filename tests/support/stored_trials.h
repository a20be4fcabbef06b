// What a store holds, reduced to what tests compare: each trial's status and content digest.
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "explora/store.h"

namespace explora::testing {

/// trial id -> "status:content digest" of every trial in the store at `path`.
inline std::map<std::string, std::string> trial_digests(const std::filesystem::path& path) {
  auto store = Store::open(path.string(), OpenMode::kReadOnly);
  std::map<std::string, std::string> out;
  for (const StoredTrial& t : store->trials()) out[t.trial_id] = t.status + ":" + store->content_digest(t.trial_id);
  return out;
}

}  // namespace explora::testing

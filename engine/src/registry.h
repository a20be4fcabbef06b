// A name -> registration table shared by the planner and SLAM registries. Private.
#pragma once

#include <algorithm>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace explora::detail {

template <class Registration> class Registry {
 public:
  void add(Registration r) {
    std::lock_guard lock(mutex_);
    auto it = std::find_if(entries_.begin(), entries_.end(), [&](const Registration& e) { return e.name == r.name; });
    if (it != entries_.end()) *it = std::move(r);
    else entries_.push_back(std::move(r));
    std::sort(entries_.begin(), entries_.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  }
  std::vector<Registration> all() const {
    std::lock_guard lock(mutex_);
    return entries_;
  }
  /// A copy, so that a registration replaced meanwhile (from another thread) cannot dangle.
  std::optional<Registration> find(const std::string& name) const {
    std::lock_guard lock(mutex_);
    for (const auto& e : entries_)
      if (e.name == name) return e;
    return std::nullopt;
  }
  std::vector<std::string> names() const {
    std::lock_guard lock(mutex_);
    std::vector<std::string> out;
    for (const auto& e : entries_) out.push_back(e.name);
    return out;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<Registration> entries_;
};

}  // namespace explora::detail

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
  }
  /// Sorted by name.
  std::vector<Registration> all() const {
    std::vector<Registration> out = in_registration_order();
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
    return out;
  }
  /// A replaced registration keeps the place of the one it replaced.
  std::vector<Registration> in_registration_order() const {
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
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<Registration> entries_;
};

}  // namespace explora::detail

// A name -> registration table shared by the planner and SLAM registries. Private.
#pragma once

#include <algorithm>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "explora/config_section.h"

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
  /// The defaults of every registration that has settings, in registration order.
  SettingsList settings() const {
    SettingsList out;
    for (const Registration& r : in_registration_order())
      if (r.settings) out.add(r.settings_key, *r.settings);
    return out;
  }
  /// add() for a registration from outside: refuses settings that could not be told apart from
  /// the rest of the section they join (check_settings_key).
  void add_checked(Registration r, const std::vector<std::string>& reserved, const std::string& prefix);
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

/// The names a config section visits (its fields and sections), for check_settings_key.
struct FieldNames {
  std::vector<std::string> names;
  template <class T> void field(const char* name, T&, const char*, const char*) { names.emplace_back(name); }
  template <class S> void section(const char* name, S&) { names.emplace_back(name); }
};

/// The names of a config section's own fields and sections, without the registered settings it
/// holds in `settings` (PlannerConfig::strategies, say).
template <class Config> std::vector<std::string> own_names(SettingsList Config::*settings) {
  Config config;
  config.*settings = SettingsList();
  FieldNames names;
  config.visit(names);
  return names.names;
}

/// Refuses (std::invalid_argument) settings that could not be told apart from the rest of the
/// section they join (`prefix`: planner, slam): settings without a key, a key that is one of
/// the section's own names (`reserved`), or the key of another registration's settings.
template <class Registration>
void check_settings_key(const Registration& r, const std::vector<Registration>& registered,
                        const std::vector<std::string>& reserved, const std::string& prefix) {
  if (!r.settings) return;
  const auto refuse = [&](const std::string& why) {
    throw std::invalid_argument("the settings of " + prefix + " '" + r.name + "': " + why);
  };
  if (r.settings_key.empty()) refuse("settings need a settings_key");
  for (const std::string& name : reserved)
    if (name == r.settings_key) refuse(prefix + "." + r.settings_key + " is a field of " + prefix + " itself");
  for (const Registration& e : registered)
    if (e.name != r.name && e.settings && e.settings_key == r.settings_key)
      refuse(prefix + "." + r.settings_key + " already holds the settings of '" + e.name + "'");
}

template <class Registration>
void Registry<Registration>::add_checked(Registration r, const std::vector<std::string>& reserved,
                                         const std::string& prefix) {
  check_settings_key(r, in_registration_order(), reserved, prefix);
  add(std::move(r));
}

}  // namespace explora::detail

// Configuration sections whose type the code that visits them does not know: the settings of a
// strategy or a SLAM back end, registered with it (PlannerRegistration::settings,
// SlamRegistration::settings), so that PlannerConfig, SlamConfig and every visitor (YAML,
// `--set`, JSON, `explora list`) serve a strategy or back end they do not name.
//
// The visitors are templates (validator.h); a section held by pointer can only be visited
// through a virtual call, so ConfigVisitor spells out the field types of the protocol and
// VisitorAdapter forwards them to whichever visitor is at work.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

#include "explora/validator.h"

namespace explora {

class ConfigVisitor;

/// Anything with a field list, seen through a virtual call.
class VisitableSection {
 public:
  virtual ~VisitableSection() = default;
  virtual void accept(ConfigVisitor& visitor) = 0;
  /// The protocol's entry point: any visitor V of validator.h's protocol.
  template <class V> void visit(V& visitor);
};

/// The field types of the config protocol (validator.h), as virtual calls.
class ConfigVisitor {
 public:
  virtual ~ConfigVisitor() = default;
  virtual void field(const char* name, bool& value, const char* unit, const char* doc) = 0;
  virtual void field(const char* name, int& value, const char* unit, const char* doc) = 0;
  virtual void field(const char* name, std::uint64_t& value, const char* unit, const char* doc) = 0;
  virtual void field(const char* name, double& value, const char* unit, const char* doc) = 0;
  virtual void field(const char* name, std::string& value, const char* unit, const char* doc) = 0;
  virtual void field(const char* name, std::vector<double>& value, const char* unit, const char* doc) = 0;
  virtual void section(const char* name, VisitableSection& sub) = 0;

  /// A nested struct of the section (reactive's behaviour gains, say).
  template <class S> void section(const char* name, S& sub) {
    Ref<S> ref(sub);
    section(name, static_cast<VisitableSection&>(ref));
  }

 private:
  template <class S> class Ref final : public VisitableSection {
   public:
    explicit Ref(S& sub) : sub_(sub) {}
    void accept(ConfigVisitor& visitor) override { sub_.visit(visitor); }

   private:
    S& sub_;
  };
};

/// Forwards each call to a visitor of the template protocol.
template <class V> class VisitorAdapter final : public ConfigVisitor {
 public:
  explicit VisitorAdapter(V& inner) : inner_(inner) {}
  void field(const char* n, bool& v, const char* u, const char* d) override { inner_.field(n, v, u, d); }
  void field(const char* n, int& v, const char* u, const char* d) override { inner_.field(n, v, u, d); }
  void field(const char* n, std::uint64_t& v, const char* u, const char* d) override { inner_.field(n, v, u, d); }
  void field(const char* n, double& v, const char* u, const char* d) override { inner_.field(n, v, u, d); }
  void field(const char* n, std::string& v, const char* u, const char* d) override { inner_.field(n, v, u, d); }
  void field(const char* n, std::vector<double>& v, const char* u, const char* d) override {
    inner_.field(n, v, u, d);
  }
  void section(const char* n, VisitableSection& sub) override { inner_.section(n, sub); }

 private:
  V& inner_;
};

template <class V> void VisitableSection::visit(V& visitor) {
  VisitorAdapter<V> adapter(visitor);
  accept(adapter);
}

/// A strategy's or back end's settings: a config struct of the protocol behind a virtual
/// interface.
class SettingsSection : public VisitableSection {
 public:
  virtual std::unique_ptr<SettingsSection> clone() const = 0;
  virtual void validate(Validator& check) const = 0;
};

template <class Config> class SettingsOf final : public SettingsSection {
 public:
  explicit SettingsOf(Config value = {}) : value(std::move(value)) {}
  void accept(ConfigVisitor& visitor) override { value.visit(visitor); }
  std::unique_ptr<SettingsSection> clone() const override { return std::make_unique<SettingsOf>(value); }
  void validate(Validator& check) const override { value.validate(check); }

  Config value;
};

/// The sections of every registration that has settings, in registration order (the order of
/// the stored JSON and of `explora list`). Copies are deep.
class SettingsList {
 public:
  SettingsList() = default;
  SettingsList(const SettingsList& other) {
    for (const Entry& e : other.entries_) entries_.push_back({e.key, e.section->clone()});
  }
  SettingsList& operator=(const SettingsList& other) {
    if (this != &other) *this = SettingsList(other);
    return *this;
  }
  SettingsList(SettingsList&&) noexcept = default;
  SettingsList& operator=(SettingsList&&) noexcept = default;

  /// Appends a copy of `defaults` as the section `key` (the `market` of planner.market.*).
  void add(std::string key, const SettingsSection& defaults) { entries_.push_back({std::move(key), defaults.clone()}); }

  /// The settings of type Config (MarketConfig, say); throws std::logic_error when no
  /// registration brought them.
  template <class Config> Config& get() { return find<Config>(*this); }
  template <class Config> const Config& get() const { return find<Config>(*this); }

  template <class V> void visit(V& v) {
    for (Entry& e : entries_) v.section(e.key.c_str(), *e.section);
  }
  void validate(Validator& check) const {
    for (const Entry& e : entries_) {
      Validator section = check.nested(e.key);
      e.section->validate(section);
    }
  }

 private:
  struct Entry {
    std::string key;
    std::unique_ptr<SettingsSection> section;
  };
  // for a const and a mutable list alike (get() const hands the result out as const)
  template <class Config, class Self> static auto& find(Self& self) {
    for (auto& e : self.entries_)
      if (auto* s = dynamic_cast<SettingsOf<Config>*>(e.section.get())) return s->value;
    throw std::logic_error(std::string("no registration has settings of type ") + typeid(Config).name());
  }
  std::vector<Entry> entries_;
};

}  // namespace explora

#include "explora/slam.h"

#include "explora/config.h"
#include "explora/error.h"
#include "registry.h"
#include "slam/ekf_slam.h"
#include "slam/fastslam.h"
#include "slam/ground_truth.h"

namespace explora {
namespace {

// built-ins are registered on first use, not by static initialisers (a static library would
// drop those objects)
detail::Registry<SlamRegistration>& registry() {
  static detail::Registry<SlamRegistration>* r = [] {
    auto* reg = new detail::Registry<SlamRegistration>();
    reg->add(ground_truth_registration());
    reg->add(ekf_registration());
    reg->add(pf_registration());
    return reg;
  }();
  return *r;
}

}  // namespace

SettingsList registered_backend_settings() {
  std::vector<SettingsPrototype> prototypes;
  for (const SlamRegistration& r : registry().in_registration_order())
    if (r.settings) prototypes.push_back({r.settings_key, r.settings});
  return SettingsList(prototypes);
}

void SlamConfig::validate(Validator& check) const {
  check.one_of("backend", backend, registry().names());
  backends.validate(check);
}

void register_slam_backend(SlamRegistration registration) {
  SlamConfig common;
  common.backends = SettingsList();
  detail::FieldNames own;
  common.visit(own);
  detail::check_settings_key(registration, registry().in_registration_order(), own.names, "slam");
  registry().add(std::move(registration));
}

std::vector<SlamRegistration> slam_backends() { return registry().all(); }

std::unique_ptr<SlamBackend> make_slam_backend(const TrialConfig& config) {
  const std::optional<SlamRegistration> r = registry().find(config.slam.backend);
  if (!r) {
    std::string names;
    for (const auto& n : registry().names()) names += (names.empty() ? "" : ", ") + n;
    throw InputError({"configuration", 0, 0}, "slam.backend", config.slam.backend, "must be one of: " + names);
  }
  return r->factory(config);
}

SlamMemory slam_memory_estimate(const TrialConfig& config, double scenario_landmarks) {
  const std::optional<SlamRegistration> r = registry().find(config.slam.backend);
  if (r && r->memory) return r->memory(config, scenario_landmarks);
  return {0.0, config.slam.backend + " state (not estimated)"};
}

}  // namespace explora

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
detail::Registry<SlamRegistration>& backend_registry() {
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

SettingsList registered_backend_settings() { return backend_registry().settings(); }

void SlamConfig::validate(Validator& check) const {
  check.one_of("backend", backend, backend_registry().names());
  backends.validate(check);
}

void register_slam_backend(SlamRegistration registration) {
  backend_registry().add_checked(std::move(registration), detail::own_names(&SlamConfig::backends), "slam");
}

std::vector<SlamRegistration> slam_backends() { return backend_registry().all(); }

std::unique_ptr<SlamBackend> make_slam_backend(const TrialConfig& config) {
  const std::optional<SlamRegistration> r = backend_registry().find(config.slam.backend);
  if (!r) {
    std::string names;
    for (const auto& n : backend_registry().names()) names += (names.empty() ? "" : ", ") + n;
    throw InputError({"configuration", 0, 0}, "slam.backend", config.slam.backend, "must be one of: " + names);
  }
  return r->factory(config);
}

SlamMemory slam_memory_estimate(const TrialConfig& config, double scenario_landmarks) {
  const std::optional<SlamRegistration> r = backend_registry().find(config.slam.backend);
  if (r && r->memory) return r->memory(config, scenario_landmarks);
  return {0.0, config.slam.backend + " state (not estimated)"};
}

}  // namespace explora

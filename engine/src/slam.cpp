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

void EkfConfig::validate(Validator& check) const {
  check.one_of("association", association, {"appearance", "known", "nn", "jcbb"});
  check.gt("descriptor_threshold", descriptor_threshold, 0.0);
  check.one_of("nearest_by", nearest_by, {"descriptor", "mahalanobis"});
  check.require(gate_quantile > 0.0 && gate_quantile < 1.0, "gate_quantile", Validator::str(gate_quantile),
                "must be in (0, 1)");
  check.require(new_landmark_quantile > 0.0 && new_landmark_quantile < 1.0, "new_landmark_quantile",
                Validator::str(new_landmark_quantile), "must be in (0, 1)");
  check.require(new_landmark_quantile >= gate_quantile, "new_landmark_quantile", Validator::str(new_landmark_quantile),
                "must be >= gate_quantile");
  check.ge("confirm_after", confirm_after, 1);
  check.ge("max_landmarks", max_landmarks, 1);
  check.one_of("measurement_space", measurement_space, {"pixel", "point"});
  check.ge("new_landmark_max_depth", new_landmark_max_depth, 0.0);
}

void SlamConfig::validate(Validator& check) const {
  check.one_of("backend", backend, registry().names());
  auto e = check.nested("ekf");
  ekf.validate(e);
  auto p = check.nested("pf");
  pf.validate(p);
}

void register_slam_backend(SlamRegistration registration) { registry().add(std::move(registration)); }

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

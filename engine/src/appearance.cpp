#include "explora/appearance.h"

#include <algorithm>
#include <limits>

#include "explora/rng.h"
#include "explora/scenario.h"

namespace explora {

void AppearanceConfig::validate(Validator& check) const {
  check.one_of("descriptors", descriptors, {"index", "random"});
  check.in_range("length", length, 1, kMaxDescriptorLength);
  if (descriptors == "index")
    check.require(length == 1, "length", Validator::str(length), "must be 1 for index descriptors");
  check.ge("noise", noise, 0.0);
  check.in_range("lookalike_fraction", lookalike_fraction, 0.0, 1.0);
}

std::vector<Descriptor> landmark_descriptors(const std::vector<Landmark>& landmarks, const AppearanceConfig& config,
                                             std::uint64_t trial_seed) {
  Rng rng = Rng::stream(trial_seed, StreamKind::kAppearance, 0);
  const int n = static_cast<int>(landmarks.size());
  std::vector<Descriptor> out(n);
  for (int i = 0; i < n; ++i) {
    if (config.descriptors == "index") {
      out[i] = Descriptor::Constant(1, static_cast<double>(landmarks[i].id));
    } else {
      out[i].resize(config.length);
      for (int k = 0; k < config.length; ++k) out[i][k] = rng.uniform();
    }
  }
  if (n < 2) return out;
  // the look-alikes: a share of the landmarks (leaving one at least), each taking the descriptor
  // of one of the others, so that n - lookalikes distinct descriptors remain
  const int lookalikes = std::min(n - 1, static_cast<int>(config.lookalike_fraction * n + 0.5));
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  // a partial Fisher-Yates shuffle: order[0, lookalikes) are the look-alikes
  for (int i = 0; i < lookalikes; ++i)
    std::swap(order[i], order[i + static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(n - i)))]);
  for (int i = 0; i < lookalikes; ++i) {
    const int original = order[lookalikes + static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(n - lookalikes)))];
    out[order[i]] = out[original];
  }
  return out;
}

double descriptor_distance(const Descriptor& a, const Descriptor& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  return (a - b).norm();
}

}  // namespace explora

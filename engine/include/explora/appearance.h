// Landmark appearance (reference 4.2): every landmark carries a descriptor and every stereo
// observation a noisy copy of it, so that a back end can associate by appearance as the original
// tool does (a descriptor distance under a threshold, then the chi-square gate). How distinctive
// the landmarks are is configured, so that association errors can be studied: the noise of an
// observed descriptor, and a share of look-alikes that carry another landmark's descriptor.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "explora/validator.h"

namespace explora {

struct Landmark;

inline constexpr int kMaxDescriptorLength = 16;
/// A descriptor of 1 to kMaxDescriptorLength values, held without a heap allocation.
using Descriptor = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDescriptorLength, 1>;

struct AppearanceConfig {
  // index: the landmark's id as a 1-value descriptor (the original tool's; distinct landmarks are
  // 1 apart); random: uniform in [0, 1]^length, drawn from the trial seed; typically index
  std::string descriptors = "index";
  int length = 1;                   // count, values per descriptor (1 for index); typically 1, or 8 for random
  double noise = 0.0;               // std-dev of each value of an observed descriptor; typically 0
  double lookalike_fraction = 0.0;  // 1, share of landmarks that carry another landmark's descriptor; typically 0

  template <class V> void visit(V& v) {
    v.field("descriptors", descriptors, "", "landmark descriptors: index (the original tool's) or random");
    v.field("length", length, "count", "values per descriptor (1 for index)");
    v.field("noise", noise, "1", "std-dev of each value of an observed descriptor");
    v.field("lookalike_fraction", lookalike_fraction, "1", "share of landmarks that carry another landmark's descriptor");
  }
  void validate(Validator& check) const;
};

/// The true descriptor of every landmark, in the order of `landmarks`. Look-alikes (chosen from
/// the trial seed's appearance stream) copy the descriptor of another, randomly chosen landmark.
std::vector<Descriptor> landmark_descriptors(const std::vector<Landmark>& landmarks, const AppearanceConfig& config,
                                             std::uint64_t trial_seed);

/// Euclidean distance between two descriptors; +inf when their lengths differ.
double descriptor_distance(const Descriptor& a, const Descriptor& b);

}  // namespace explora

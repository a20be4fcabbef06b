// Rescaling of a field of scores to [0, 1], as the behaviour-based rules combine them.
#pragma once

#include <algorithm>
#include <vector>

namespace explora {

/// Maps the values of `f` linearly onto [0, 1] (all 0 when they are all equal).
inline void normalise_to_unit_range(std::vector<double>& f) {
  if (f.empty()) return;
  const auto [lo, hi] = std::minmax_element(f.begin(), f.end());
  const double min = *lo, range = *hi - *lo;
  for (double& v : f) v = range > 0.0 ? (v - min) / range : 0.0;
}

}  // namespace explora

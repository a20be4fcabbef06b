#include "slam/resampling.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace explora {

bool normalize_log_weights(std::vector<double>& log_weights, std::vector<double>& weights) {
  double top = -std::numeric_limits<double>::infinity();
  for (double l : log_weights)
    if (std::isfinite(l)) top = std::max(top, l);
  weights.resize(log_weights.size());
  if (!std::isfinite(top)) return false;
  double sum = 0.0;
  for (std::size_t i = 0; i < log_weights.size(); ++i) {
    log_weights[i] -= top;
    weights[i] = std::exp(log_weights[i]);  // exp(-inf) = 0: a NaN is caught by the health check
    sum += weights[i];
  }
  for (double& w : weights) w /= sum;
  return true;
}

double effective_sample_size(const std::vector<double>& weights) {
  double sq = 0.0;
  for (double w : weights) sq += w * w;
  return sq > 0.0 ? 1.0 / sq : 0.0;
}

void low_variance_resample(const std::vector<double>& weights, Rng& rng, std::vector<int>& parents) {
  const int m = static_cast<int>(weights.size());
  assert(m > 0);
  parents.resize(m);
  const double step = 1.0 / m;
  const double r = rng.uniform() * step;
  double c = weights[0];
  int i = 0;
  for (int k = 0; k < m; ++k) {
    const double u = r + k * step;
    // rounding can leave the total a hair below 1: the last particle takes the remainder
    while (u > c && i < m - 1) c += weights[++i];
    parents[k] = i;
  }
}

}  // namespace explora

// Importance weights of a particle filter kept in log space, and low-variance (systematic)
// resampling (Thrun, Burgard and Fox, Probabilistic Robotics, table 4.4).
#pragma once

#include <vector>

#include "explora/rng.h"

namespace explora {

/// Shifts log weights so that the largest is 0 (keeps them finite over long runs) and writes the
/// normalised weights (summing to 1) into `weights`. Returns false when no weight is finite.
bool normalize_log_weights(std::vector<double>& log_weights, std::vector<double>& weights);

/// 1 / sum w^2 of normalised weights: M for uniform weights, 1 when one particle holds all.
double effective_sample_size(const std::vector<double>& weights);

/// Low-variance resampling: one uniform draw r in [0, 1/M), then the particles whose cumulative
/// weight interval holds r + m/M, m = 0..M-1. Particle i is drawn floor(M w_i) or ceil(M w_i)
/// times. Writes M parent indices, ascending, into `parents`.
void low_variance_resample(const std::vector<double>& weights, Rng& rng, std::vector<int>& parents);

}  // namespace explora

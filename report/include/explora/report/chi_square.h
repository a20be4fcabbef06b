// The band an average of K independent 3-dof NEES values lies in when the filter is consistent,
// from the engine's chi-square quantiles (explora/chi_square.h).
#pragma once

#include "explora/chi_square.h"
#include "explora/report/statistics.h"

namespace explora::report {

/// Degrees of freedom of one pose NEES (x, y, heading).
inline constexpr int kPoseDof = 3;

/// The two-sided 95% band of the mean of `count` independent pose NEES values of a consistent
/// filter: [chi2_{3K}(0.025) / K, chi2_{3K}(0.975) / K], K = count; NaN bounds when count < 1.
/// With K = 1 it is the per-step bound [0.216, 9.35].
Interval nees_band(int count);

}  // namespace explora::report

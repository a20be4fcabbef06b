// The chi-square distribution for the report's consistency checks: the band an average of K
// independent 3-dof NEES values lies in when the filter is consistent. The report keeps its own
// copy (the engine's is internal to the SLAM code), checked against it by the tests.
#pragma once

#include "explora/report/statistics.h"

namespace explora::report {

/// Chi-square cumulative distribution with dof degrees of freedom (x >= 0, dof >= 1).
double chi_square_cdf(double x, double dof);
/// The p-quantile of the chi-square distribution (0 < p < 1, dof >= 1), e.g. 9.348 for p = 0.975,
/// dof = 3.
double chi_square_quantile(double p, double dof);

/// Degrees of freedom of one pose NEES (x, y, heading).
inline constexpr int kPoseDof = 3;

/// The two-sided 95% band of the mean of `count` independent pose NEES values of a consistent
/// filter: [chi2_{3K}(0.025) / K, chi2_{3K}(0.975) / K], K = count; NaN bounds when count < 1.
/// With K = 1 it is the per-step bound [0.216, 9.35].
Interval nees_band(int count);

}  // namespace explora::report

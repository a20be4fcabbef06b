// Statistics a reviewer accepts, written out here so that every number in a report can be traced:
// summaries with t-distribution confidence intervals, the Mann-Whitney U test (tie-corrected,
// exact or normal p-values), Holm's step-down correction and bootstrap intervals of a difference.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

namespace explora::report {

/// The values a quantity can take (a time or an error is never negative, a fraction stays in
/// 0..1). A confidence interval of its mean is cut to them: the mean lies inside, so the cut
/// interval covers it exactly as often as the whole one, and no "-555 to 1033 s" is printed.
struct Range {
  double low = -std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
};

/// Below this many values a summary has no confidence interval: with 2, Student's t(0.975, 1) =
/// 12.7 makes the interval a multiple of the spread that says nothing about the mean.
inline constexpr int kMinValuesForInterval = 3;

/// Mean, median, spread and the 95% confidence interval of the mean of a sample; every field is
/// NaN when the sample is empty (an absent value, never zero), std also with n = 1, and ci_*
/// below kMinValuesForInterval values.
struct Summary {
  int n = 0;
  double mean = 0, median = 0, std = 0;  // std: sample standard deviation (n - 1)
  double ci_low = 0, ci_high = 0;        // mean -+ t(0.975, n - 1) * std / sqrt(n), cut to the Range
  double min = 0, max = 0;
};

/// Summarises the finite values (NaNs, i.e. absent values, are left out) of a quantity in `range`.
Summary summarize(const std::vector<double>& values, Range range = {});

/// The q-quantile (0..1) of a sorted sample, linear between order statistics (R type 7); the
/// median of an even sample is the mean of the middle two.
double quantile_sorted(const std::vector<double>& sorted, double q);

/// Standard normal cumulative distribution.
double normal_cdf(double z);
/// Student's t cumulative distribution with df degrees of freedom.
double student_t_cdf(double t, double df);
/// The p-quantile of Student's t (0 < p < 1), e.g. 2.776 for p = 0.975, df = 4.
double student_t_quantile(double p, double df);
/// Regularised incomplete beta function I_x(a, b).
double incomplete_beta(double a, double b, double x);

/// A closed interval; NaN bounds when it cannot be computed.
struct Interval {
  double low = 0, high = 0;
};

/// Wilson score interval (95%) of a proportion successes / trials.
Interval wilson_interval(int successes, int trials);

struct MannWhitney {
  double u = 0;        // U of sample a: pairs (x in a, y in b) with x > y, ties counting one half
  double z = 0;        // normal deviate (tie- and continuity-corrected); 0 when exact
  double p = 1;        // two-sided p-value
  bool exact = false;  // p from the exact null distribution (no ties, both samples <= 30)
};

/// Two-sided Mann-Whitney U test of a against b (NaNs left out). With ties, or a sample over
/// 30, p comes from the normal approximation with tie correction; p = 1 when either sample is
/// empty or every value is tied.
MannWhitney mann_whitney_u(const std::vector<double>& a, const std::vector<double>& b);

/// Holm's step-down adjustment of a family of p-values (same order as given), each <= 1.
std::vector<double> holm_adjust(const std::vector<double>& p);

/// Percentile bootstrap interval of mean(a) - mean(b): `resamples` resamples of each sample drawn
/// with explora::Rng(seed), so the same inputs always give the same interval. NaN bounds when a
/// sample is empty.
Interval bootstrap_mean_difference(const std::vector<double>& a, const std::vector<double>& b, double level = 0.95,
                                   int resamples = 2000, std::uint64_t seed = 0x5eedb007);

}  // namespace explora::report

// Pairwise comparisons between strategies on the same scenario, SLAM back end and team size:
// Mann-Whitney U tests with Holm's correction over all tests of a metric, a bootstrap interval of
// the difference of means, and one plain sentence per comparison.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "explora/report/aggregate.h"

namespace explora::report {

/// Metrics compared between strategies (lower is better for both).
inline constexpr const char* kComparedMetrics[] = {"exploration_time_s", "map_error_rms_m"};

struct Comparison {
  std::string metric;  // a kComparedMetrics name
  GroupKey a, b;       // same scenario, slam, robots; a has the lower (better) mean
  int n_a = 0, n_b = 0;
  double mean_a = 0, mean_b = 0, median_a = 0, median_b = 0;
  MannWhitney test;
  double p_holm = 1;          // Holm-adjusted over every comparison of this metric in the report
  Interval difference;        // bootstrap 95% interval of mean_a - mean_b
  bool significant = false;   // p_holm < alpha
  std::string sentence;       // "nearest-frontier is faster than market with 3 robots: 412 s vs 505 s, p = 0.003"
};

struct ComparisonOptions {
  double alpha = 0.05;            // family-wise error rate (Holm)
  int bootstrap_resamples = 2000;  // count; typically 2000
  std::uint64_t seed = 0x5eedb007; // bootstrap stream: fixed, so reports are reproducible
};

/// Every pair of strategies sharing scenario, slam and team size, for each compared metric where
/// both groups have at least two finished trials with a value. Ordered by scenario, slam,
/// robots, metric, then the pair.
std::vector<Comparison> compare_strategies(const Dataset& data, const std::vector<GroupAggregate>& groups,
                                           const ComparisonOptions& options = {});

}  // namespace explora::report

// Nightly use: the groups of this campaign against those of an earlier one (the baseline), with
// every change flagged that lies beyond the baseline's 95% confidence interval.
#pragma once

#include <string>
#include <vector>

#include "explora/report/aggregate.h"

namespace explora::report {

/// Metrics checked against the baseline ("completion_rate" uses the Wilson interval).
inline constexpr const char* kBaselineMetrics[] = {"completion_rate", "exploration_time_s", "explored_fraction",
                                                   "time_to_90_s", "path_length_m", "map_error_rms_m", "ate_rms_m"};

struct BaselineChange {
  GroupKey key;
  std::string metric;           // a kBaselineMetrics name
  int baseline_n = 0, current_n = 0;
  double baseline_value = 0;    // mean (or rate)
  Interval baseline_ci;         // 95% CI of the baseline's mean (t) or rate (Wilson)
  double current_value = 0;
  bool changed = false;         // current_value outside baseline_ci
  bool better = false;          // the change goes the good way (lower time/error, higher rate)
  std::string sentence;         // "market with 3 robots: exploration time 505 s -> 430 s, better (baseline 95% CI 480-530 s)"
};

struct BaselineComparison {
  std::vector<BaselineChange> changes;      // every metric of every shared group where both have values
  std::vector<GroupKey> only_current, only_baseline;
  int changed_count() const;
};

BaselineComparison compare_with_baseline(const std::vector<GroupAggregate>& current,
                                         const std::vector<GroupAggregate>& baseline);

/// True when a lower value of the metric is better.
bool lower_is_better(const std::string& metric);

}  // namespace explora::report

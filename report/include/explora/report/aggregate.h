// Statistics of recorded trials per (scenario, SLAM back end, strategy, team size): the tables and
// charts of a report are drawn from these, and report.json holds them for checking against SQL.
#pragma once

#include <compare>
#include <string>
#include <vector>

#include "explora/report/dataset.h"
#include "explora/report/nees_over_time.h"
#include "explora/report/statistics.h"

namespace explora::report {

struct GroupKey {
  std::string scenario, slam, planner;
  int robots = 0;
  auto operator<=>(const GroupKey&) const = default;
  /// "small / none / nearest-frontier / 3 robots"
  std::string label() const;
};

/// The median explored-fraction curve of a group with its interquartile band, on a common time
/// grid; a trial that has ended holds its last value.
struct ExploredBand {
  std::vector<double> time_s, median, q25, q75;
};

struct GroupAggregate {
  GroupKey key;
  int trials = 0;     // finished + failed
  int finished = 0;   // status finished (the metric summaries are over these)
  int failed = 0;
  int completed = 0;  // finished with termination done
  double completion_rate = 0;  // completed / trials
  Interval completion_ci;      // Wilson 95%
  Summary exploration_time_s, explored_fraction, occupancy_accuracy, path_length_m, collisions;
  Summary map_error_rms_m, map_error_mean_m, map_error_mrxt, ate_rms_m;
  Summary time_to_90_s, time_to_99_s;  // over the finished trials that reached the threshold
  int reached_90 = 0, reached_99 = 0;
  Summary overlap_fraction;  // dataset.h: overlap_fraction()
  Summary nees_mean, nees_in_bounds_fraction;  // when the back end reports them
  // data association (trials where it is defined); counts are per trial, summed over its steps
  Summary association_precision, association_recall;
  Summary association_true, association_false, association_missed, association_duplicates;
  Summary landmarks_rejected_full;
  NeesOverTime nees_over_time;  // empty without SLAM
  ExploredBand explored_band;
  std::vector<std::size_t> rows;           // indices into Dataset::trials, all of the group
  std::vector<std::size_t> finished_rows;  // those with status finished
};

/// The metrics a report summarises, by their report.json name.
struct MetricInfo {
  const char* name;   // report.json key, e.g. "exploration_time_s"
  const char* title;  // for people, e.g. "exploration time"
  const char* unit;   // "s", "m", "" (fractions shown as %)
  bool percent;       // a fraction in 0..1 shown as a percentage
  double TrialRow::*trial_field;
  Summary GroupAggregate::*group_field;
};
const std::vector<MetricInfo>& metric_infos();
const MetricInfo& metric_info(const std::string& name);

/// One aggregate per group, sorted by key.
std::vector<GroupAggregate> aggregate(const Dataset& data);

/// The values of one metric over a group's finished trials (NaN where absent).
std::vector<double> metric_values(const Dataset& data, const GroupAggregate& group, double TrialRow::*field);

}  // namespace explora::report

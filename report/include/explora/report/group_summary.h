// Aggregates of recorded trials per (scenario, SLAM back end, strategy, team size): the first
// brick of the comparison report. Reads only the store.
#pragma once

#include <string>
#include <vector>

#include "explora/store.h"

namespace explora::report {

struct GroupSummary {
  std::string scenario;
  std::string slam;
  std::string planner;
  int robots = 0;
  int trials = 0;                       // recorded (finished or failed)
  int completed = 0;                    // finished with termination "done"
  double exploration_time_mean_s = 0;   // over finished trials (NaN where none reports it)
  double exploration_time_std_s = 0;    // sample std-dev (0 with one trial)
  double explored_fraction_mean = 0;
  double path_length_mean_m = 0;
};

/// One row per group, sorted by scenario, slam, planner, robots. Running trials are left out.
std::vector<GroupSummary> summarize_groups(const Store& store);

/// The groups as a fixed-width text table.
std::string format_group_table(const std::vector<GroupSummary>& groups);

}  // namespace explora::report

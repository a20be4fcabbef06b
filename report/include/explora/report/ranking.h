// The ranking table: strategies of one scenario and SLAM back end ordered by their mean rank over
// the team sizes (rank 1 = lowest mean exploration time at that team size).
#pragma once

#include <string>
#include <vector>

#include "explora/report/aggregate.h"
#include "explora/report/comparison.h"

namespace explora::report {

struct RankingRow {
  std::string scenario, slam, planner;
  int position = 0;            // 1-based within (scenario, slam); ties share a position
  double mean_rank_time = 0;   // mean over team sizes of the rank by mean exploration time (ties averaged)
  double mean_rank_error = 0;  // the same by mean map error RMS; NaN without map errors
  int team_sizes = 0;          // team sizes with a finished trial
  int trials = 0;
  double completion_rate = 0;  // completed / trials over all team sizes
  int wins = 0, losses = 0;    // significant pairwise comparisons (either metric) won / lost
};

/// One row per (scenario, slam, planner), ordered by scenario, slam, position, planner.
std::vector<RankingRow> rank_strategies(const std::vector<GroupAggregate>& groups, const std::vector<Comparison>& comparisons);

}  // namespace explora::report

// The pose NEES of a group over simulated time: at each of a few common times the mean over the
// robots of the group's trials, with the chi-square band that mean lies in when the filter is
// consistent. The trials of a group share no trajectory, so this checks the average time by
// time; it is not the Monte-Carlo test of `explora consistency` (one trajectory, fresh noise).
#pragma once

#include <cstddef>
#include <vector>

#include "explora/report/dataset.h"

namespace explora::report {

/// Common times: 0 to the group's last recorded step, this many intervals.
inline constexpr int kNeesPoints = 60;

struct NeesOverTime {
  std::vector<double> time_s;
  std::vector<double> mean;       // sum of the robots' NEES / count (3 for a consistent filter)
  std::vector<double> low, high;  // nees_band(count)
  std::vector<int> count;         // robot NEES values averaged (trials x robots with a NEES)
  bool empty() const { return time_s.empty(); }
};

/// At each time t, each trial of `rows` still running at t (its last step at or after t)
/// contributes its latest team step at or before t: the sum of its robots' NEES and their number.
/// Times where no trial contributes are left out; empty when no trial has a NEES (SLAM none).
NeesOverTime nees_over_time(const Dataset& data, const std::vector<std::size_t>& rows);

}  // namespace explora::report

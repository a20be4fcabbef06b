// Per-trial results, compared against the truth at the end of each step and of the trial.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "explora/occupancy_grid.h"

namespace explora {

inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

struct TrialMetrics {
  double exploration_time_s = 0;    // simulated time when exploration ended
  int steps = 0;
  double explored_fraction = 0;     // reachable free truth cells known in the estimated grid
  double occupancy_accuracy = 0;    // known cells whose free/occupied class matches the truth
  std::vector<double> path_length_m;  // per robot, true path
  double path_length_total_m = 0;
  int collisions = 0;               // steps on which a robot's motion was blocked
  // SLAM (NaN when the back end is `none`)
  double map_error_rms_m = kNoValue;
  double map_error_mean_m = kNoValue;
  double map_error_mrxt = kNoValue;
  double ate_rms_m = kNoValue;
  int landmarks_mapped = 0;
};

struct TrialResult {
  std::string status = "running";  // running | finished | failed
  std::string termination;         // done | step_cap | stuck | error
  std::string reason;              // why it ended, in words
  TrialMetrics metrics;
  nlohmann::ordered_json to_json() const;  // the metrics and status, flat
};

/// Explored fraction: cells that are reachable free in the truth and known (free or occupied) in
/// the estimate, over the reachable free cells.
double explored_fraction(const std::vector<std::uint8_t>& reachable_free, const OccupancyGrid& grid);

/// Occupancy accuracy over the known cells: a known cell is right when a truth cell of the same
/// class (free or occupied) lies within `tolerance_cells` of it.
double occupancy_accuracy(const std::vector<std::uint8_t>& truth_occupied, const OccupancyGrid& grid,
                          int tolerance_cells = 1);

}  // namespace explora

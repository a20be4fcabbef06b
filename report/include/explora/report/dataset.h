// The recorded trials a report is about, read once (read-only) from one or many stores: each
// trial's stored metrics plus what the report derives from its steps (time to 90% / 99%
// explored, the explored-fraction curve, the overlap between robots).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace explora::report {

/// Explored-fraction thresholds whose first crossing time is reported.
inline constexpr double kExploredThresholds[2] = {0.90, 0.99};

/// One team step's pose NEES: the sum over the robots whose covariance was invertible, and how
/// many they were (team_steps.nees, nees_dof / 3).
struct NeesSample {
  double time = 0;  // s, simulated
  double nees = 0;  // sum over `robots` robots, 3 dof each
  int robots = 0;
};

struct TrialRow {
  std::string source;  // the database it was read from
  std::string trial_id, scenario, slam, planner;
  int robots = 0;
  std::uint64_t seed = 0;
  std::string status;       // finished | failed (running trials are not loaded)
  std::string termination;  // done | step_cap | stuck | error
  std::string reason;
  int steps = 0;
  // metrics_json values; NaN where the key is missing or null (absent, never zero)
  double exploration_time_s = 0, explored_fraction = 0, occupancy_accuracy = 0, path_length_m = 0;
  double collisions = 0, map_error_rms_m = 0, map_error_mean_m = 0, map_error_mrxt = 0, ate_rms_m = 0;
  double landmarks_mapped = 0, nees_mean = 0, nees_in_bounds_fraction = 0;
  // data association against the true ids (NaN when undefined, e.g. nothing matched); the
  // counts are summed over the trial's steps
  double association_precision = 0, association_recall = 0;
  double association_true = 0, association_false = 0, association_missed = 0, association_duplicates = 0;
  double landmarks_rejected_full = 0;  // new landmarks refused because the map was full
  // from team_steps: first simulated time with explored_fraction >= 0.90 / 0.99; NaN if never
  double time_to_90_s = 0, time_to_99_s = 0;
  // from the robots' true trajectories (see overlap_fraction()); NaN with one robot
  double overlap_fraction = 0;
  // (time s, explored fraction) of every team step, thinned to at most kCurvePoints points
  std::vector<std::pair<double, double>> explored_curve;
  // every team step with a pose NEES (none without SLAM), in time order; not thinned, so that
  // the NEES over time reads the very steps SQL would
  std::vector<NeesSample> nees_steps;

  bool completed() const { return status == "finished" && termination == "done"; }
};

inline constexpr int kCurvePoints = 200;

struct Dataset {
  std::vector<std::string> sources;  // databases, as given
  std::vector<TrialRow> trials;      // finished and failed trials, in source then trial-id order
  int running_skipped = 0;           // trials still 'running' (incomplete), left out
  int duplicates_skipped = 0;        // trial ids already read from an earlier database
  std::map<std::string, int> code_versions;  // trials read, per build that recorded them
};

struct LoadOptions {
  bool overlap = true;  // read robot_steps to compute the overlap between robots
};

/// Reads every finished or failed trial of the databases. A trial id seen in an earlier database
/// is skipped: equal ids mean equal inputs, hence equal results from the same build. Throws
/// InputError naming the file when one is not a readable explora store.
Dataset load_dataset(const std::vector<std::string>& databases, const LoadOptions& options = {});

/// Which builds recorded the trials, for the report's header: "Recorded by explora 0.1.0+g... (105
/// trials)." With more than one build it names each and warns that they may differ.
std::string describe_code_versions(const Dataset& data);

/// The overlap between robots of one trial: of the team's true path length, the fraction
/// travelled within `radius` (the laser range) of a point another robot had already been at, at
/// an earlier step. 0: the robots never re-covered each other's ground; NaN with one robot or
/// no motion. paths[r][k] is robot r's true position at the k-th recorded step.
double overlap_fraction(const std::vector<std::vector<std::pair<double, double>>>& paths, double radius);

}  // namespace explora::report

// Per-trial results, compared against the truth at the end of each step and of the trial.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "explora/occupancy_grid.h"

namespace explora {

inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

struct MapError;

struct TrialMetrics {
  double exploration_time_s = 0;    // simulated time when exploration ended
  int steps = 0;
  double explored_fraction = 0;     // footprint-reachable free truth cells (World::footprint_reachable) known in the estimated grid
  double occupancy_accuracy = 0;    // known cells whose free/occupied class matches the truth
  std::vector<double> path_length_m;  // per robot, true path
  double path_length_total_m = 0;
  int collisions = 0;               // steps on which a robot's motion was blocked
  int guarded_commands = 0;         // robot-steps whose command the footprint guard replaced (motion_guard.h)
  int retreats = 0;                 // wedged robots that backed out along their track (controller.wedge_window)
  // SLAM (NaN when the back end is `none`)
  double map_error_rms_m = kNoValue;
  double map_error_mean_m = kNoValue;
  double map_error_mrxt = kNoValue;
  double ate_rms_m = kNoValue;
  int landmarks_mapped = 0;
  double map_error_median_m = kNoValue;
  double map_error_max_m = kNoValue;
  int landmarks_seen = 0;            // distinct true landmarks observed by any robot
  int landmark_duplicates = 0;       // estimated landmarks beyond the first for one true landmark
  std::vector<double> ate_rms_per_robot_m;
  std::vector<double> final_pose_error_m;  // per robot, position error at the end
  double nees_mean = kNoValue;             // mean pose NEES per robot-step (3 dof)
  double nees_in_bounds_fraction = kNoValue;  // robot-steps with NEES inside the two-sided 95% chi2(3) bounds
  double nis_mean = kNoValue;              // mean NIS per degree of freedom over the steps with updates
  std::vector<double> nees_mean_per_robot;  // mean pose NEES of each robot (3 dof)
  // data association against the true ids the observations carry, summed over the steps
  long association_true = 0;        // observations matched to a landmark of their true landmark
  long association_false = 0;       // matched to a landmark of another true landmark
  long association_missed = 0;      // not matched although the map held their true landmark
  long association_duplicates = 0;  // of those, started a second landmark of it
  long landmarks_rejected_full = 0; // new landmarks refused because the map held slam.*.max_landmarks
  double association_precision = kNoValue;  // true / (true + false)
  double association_recall = kNoValue;     // true / (true + missed)
  // dead reckoning beside the estimator (replays of recorded data; NaN / empty otherwise)
  double dead_reckoning_ate_rms_m = kNoValue;
  std::vector<double> dead_reckoning_ate_rms_per_robot_m;

  /// Copies the map error's fields (rms, mean, median, max, mrxt, duplicates), not `mapped`.
  void set_map_error(const MapError& error);

  /// The one list of the metrics with their stored names (metrics_json, `explora run --json`):
  /// written, read back and turned into columns from here. v.field(key, member) takes a double,
  /// an int, a long or a std::vector<double>; the order is the stored order.
  template <class V> void visit(V& v) { fields(*this, v); }
  template <class V> void visit(V& v) const { fields(*this, v); }

 private:
  // the list itself, for a const and a mutable TrialMetrics alike
  template <class Self, class V> static void fields(Self& self, V& v) {
    v.field("exploration_time_s", self.exploration_time_s);
    v.field("steps", self.steps);
    v.field("explored_fraction", self.explored_fraction);
    v.field("occupancy_accuracy", self.occupancy_accuracy);
    v.field("path_length_m", self.path_length_total_m);
    v.field("path_length_per_robot_m", self.path_length_m);
    v.field("collisions", self.collisions);
    v.field("guarded_commands", self.guarded_commands);
    v.field("retreats", self.retreats);
    v.field("map_error_rms_m", self.map_error_rms_m);
    v.field("map_error_mean_m", self.map_error_mean_m);
    v.field("map_error_mrxt", self.map_error_mrxt);
    v.field("ate_rms_m", self.ate_rms_m);
    v.field("landmarks_mapped", self.landmarks_mapped);
    v.field("map_error_median_m", self.map_error_median_m);
    v.field("map_error_max_m", self.map_error_max_m);
    v.field("landmarks_seen", self.landmarks_seen);
    v.field("landmark_duplicates", self.landmark_duplicates);
    v.field("ate_rms_per_robot_m", self.ate_rms_per_robot_m);
    v.field("final_pose_error_m", self.final_pose_error_m);
    v.field("nees_mean", self.nees_mean);
    v.field("nees_in_bounds_fraction", self.nees_in_bounds_fraction);
    v.field("nis_mean", self.nis_mean);
    v.field("nees_mean_per_robot", self.nees_mean_per_robot);
    v.field("association_true", self.association_true);
    v.field("association_false", self.association_false);
    v.field("association_missed", self.association_missed);
    v.field("association_duplicates", self.association_duplicates);
    v.field("landmarks_rejected_full", self.landmarks_rejected_full);
    v.field("association_precision", self.association_precision);
    v.field("association_recall", self.association_recall);
    v.field("dead_reckoning_ate_rms_m", self.dead_reckoning_ate_rms_m);
    v.field("dead_reckoning_ate_rms_per_robot_m", self.dead_reckoning_ate_rms_per_robot_m);
  }
};

/// Landmark map error by true identity (no alignment: the start poses fix the frame).
struct MapError {
  double rms_m = kNoValue;     // sqrt(mean |e|^2)
  double mean_m = kNoValue;    // mean |e|
  double median_m = kNoValue;
  double max_m = kNoValue;
  double mrxt = kNoValue;      // the original tool's sqrt(mean |e|) (reference 2.8), m^0.5
  int mapped = 0;              // estimated landmarks with a true identity
  int duplicates = 0;          // estimated landmarks beyond the first per true landmark
};

struct Landmark;
struct LandmarkEstimate;
MapError landmark_map_error(const std::vector<LandmarkEstimate>& estimate, const std::vector<Landmark>& truth);

struct TrialResult {
  std::string status = "running";  // running | finished | failed
  std::string termination;         // done | step_cap | stuck | error
  std::string reason;              // why it ended, in words
  TrialMetrics metrics;
  nlohmann::ordered_json to_json() const;  // the metrics and status, flat
  /// The inverse of to_json (the stored metrics_json with the trial's status). A number that is
  /// null or that an older build did not write reads as NaN (absent, never zero); a missing count
  /// or list keeps its default (0, empty). Throws nlohmann::json errors on a value of the wrong type.
  static TrialResult from_json(const nlohmann::json& json);
};

/// Explored fraction: cells that are reachable free in the truth and known (free or occupied) in
/// the estimate, over the reachable free cells.
double explored_fraction(const std::vector<std::uint8_t>& reachable_free, const OccupancyGrid& grid);

/// Occupancy accuracy over the known cells: a known cell is right when a truth cell of the same
/// class (free or occupied) lies within `tolerance_cells` of it.
double occupancy_accuracy(const std::vector<std::uint8_t>& truth_occupied, const OccupancyGrid& grid,
                          int tolerance_cells = 1);

}  // namespace explora

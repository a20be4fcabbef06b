// What a trial will allocate, estimated from its scenario and configuration before anything is
// allocated, and the budget that refuses a trial too large for the machine with the numbers
// (docs/reliability.md). The estimate is an upper bound of the large arrays, not of every byte.
#pragma once

#include <functional>
#include <string>

namespace explora {

struct Scenario;
struct TrialConfig;

/// Limits of the machine a trial runs on. Not part of the trial's configuration: a limit decides
/// whether a trial runs and how fast, never what it computes, so it is not in the trial id.
struct ResourceLimits {
  double memory_budget_mb = 4096.0;  // MiB one trial may use; typically 4096 (campaign jobs x this < RAM)
  // threads one trial may use (its robots' scans, independent goal choices, writing its records;
  // the same bits with any count); typically 1 in a campaign, whose jobs use the cores, and the
  // core count for a single run; 0 = one per core
  int threads = 1;
  // how many of those threads the trial may use now, asked between steps (a campaign's share of
  // its cores among the trials running: the last trials take the cores the others freed); empty:
  // all of them throughout
  std::function<int()> thread_share;

  /// Throws InputError (key "memory_budget_mb" or "threads") unless the budget is finite and
  /// positive and threads is 0 or more.
  void validate() const;
  /// threads, with 0 read as one per core (at least 1).
  int thread_count() const;
};

struct MemoryEstimate {
  double grid_cells = 0;   // cells of the simulation raster (a double: absurd bounds must not overflow)
  double grid_width = 0;   // cells
  double grid_height = 0;  // cells
  int threads = 1;         // the trial's (ResourceLimits::thread_count), counted in grid_bytes
  double grid_bytes = 0;   // truth raster, occupancy grid, explored bookkeeping, planners' cost maps, anchored submaps and the controller's grid
  double index_bytes = 0;  // the world's ray-casting buckets (0.25-1 m) over walls, and the landmark hash (1 m)
  double slam_bytes = 0;   // EKF covariance at its capacity, or the particles' maps
  std::string slam_what;   // what slam_bytes counts, in words

  double total_bytes() const { return grid_bytes + index_bytes + slam_bytes; }
  /// "grid 1200 x 800 cells at 0.05 m: 59 MiB; ray-casting index: 0.1 MiB; ekf covariance ...".
  std::string describe(double resolution) const;
};

/// threads: those the trial runs on (each traces scans, and may search, in arrays of its own).
MemoryEstimate estimate_trial_memory(const Scenario& scenario, const TrialConfig& config, int threads = 1);

/// Throws InputError naming the scenario file, "memory_budget_mb", the budget and the estimate
/// with its parts when the trial would need more than limits.memory_budget_mb.
void check_memory_budget(const Scenario& scenario, const TrialConfig& config, const ResourceLimits& limits);

}  // namespace explora

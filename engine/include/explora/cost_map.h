// Path costs on the estimated grid (reference 2.0): Dijkstra over 8-connected free cells, step
// cost 100 (straight) or 142 (diagonal) plus a proximity penalty of 100 x the mean occupancy
// percent in a (2r+1)^2 window, plus an extra cost for cells within r of an occupied cell. Beyond
// the reference, a cell cramped for the robot's passage radius (explora/clearance.h) is entered
// only from another cramped cell: a path leaves a tight place but never goes into one. Where that
// reaches no target, the cells within twice the radius of the start are open too. A flood fill
// with the same moves first checks that some target can be reached; where none can, the search
// (which would run to exhaustion) is skipped until a cost is asked for.
#pragma once

#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "explora/occupancy_grid.h"
#include "explora/validator.h"

namespace explora {

struct PathCostConfig {
  int inflate_cells = 3;            // cells, obstacle inflation radius r; typically 3
  double straight_cost = 100;       // per orthogonal step; typically 100
  double diagonal_cost = 142;       // per diagonal step; typically 142
  double proximity_weight = 100;    // x mean occupancy fraction (0..1) x 100 in the window; typically 100
  double inflated_cost = 2000;      // extra per cell within r of an occupied cell; typically 2000
  bool keep_clearance = true;       // paths enter cells cramped for robot.passage_radius() only to leave; false = the reference

  template <class V> void visit(V& v) {
    v.field("inflate_cells", inflate_cells, "cells", "obstacle inflation radius");
    v.field("straight_cost", straight_cost, "1", "cost of an orthogonal step");
    v.field("diagonal_cost", diagonal_cost, "1", "cost of a diagonal step");
    v.field("proximity_weight", proximity_weight, "1", "weight of the window's mean occupancy");
    v.field("inflated_cost", inflated_cost, "1", "extra cost of a cell near an obstacle");
    v.field("keep_clearance", keep_clearance, "bool",
            "paths enter cells nearer than robot.passage_radius() to an occupied cell only to leave them");
  }
  void validate(Validator& check) const;
};

/// Costs from one start cell to every reachable free cell.
class CostMap {
 public:
  static constexpr double kUnreachable = std::numeric_limits<double>::infinity();

  /// The passage radius (m) of the cramped-cell rule; 0 (the default) = no rule. Planners set it
  /// from robot.passage_radius() where path_cost.keep_clearance holds.
  void set_clearance(double radius) { clearance_ = radius; }
  double clearance() const { return clearance_; }
  /// Cells no path enters (mask[c] != 0; one byte per cell, owned by the caller, which keeps it
  /// alive and the grid's size): passages a robot failed to get through. nullptr = none. A
  /// search that starts in a closed cell ignores the mask, so that no robot is shut in.
  void set_closed(const std::vector<std::uint8_t>* mask) { closed_ = mask; }
  /// Runs Dijkstra from `start` (a cell index; its own state is not checked). When `targets` is
  /// non-empty the search stops once `stop_after` of the marked cells (targets[i] != 0) are
  /// settled (0 = all of them); `settled_targets()` lists them in settling order.
  void compute(const OccupancyGrid& grid, int start, const PathCostConfig& config,
               const std::vector<std::uint8_t>& targets = {}, int stop_after = 0);

  /// Brings the penalties and cramped cells derived from the grid up to it now, as the next
  /// compute() with the same grid and config would first do: a planner may run it beside other work.
  void prepare(const OccupancyGrid& grid, const PathCostConfig& config) { refresh_derived(grid, config); }
  /// Searches with the penalties and cramped cells of `source` (nullptr: its own) instead of
  /// deriving its own: cost maps that search the same grid at once on several threads share one
  /// derivation. source must be prepare()d for the grid and config of each compute(), with the
  /// same clearance (else compute() throws std::logic_error), and outlive this use.
  void share_derived_cells_of(const CostMap* source) { derived_source_ = source; }

  /// The cost from the start (kUnreachable where none). Where the search reached no target its
  /// costs are computed when first asked for, from the grid and closed cells of compute(), which
  /// must not have changed (a changed grid throws std::logic_error).
  double cost(int index) {
    if (deferred_ && mark_[static_cast<std::size_t>(index)] != 0) run_deferred();
    return cost_[static_cast<std::size_t>(index)];
  }
  bool reachable(int index) { return cost(index) != kUnreachable; }
  int start() const { return start_; }
  const std::vector<int>& settled_targets() const { return settled_targets_; }
  /// Cells from start to goal inclusive (empty when unreachable).
  std::vector<int> path_to(int goal);
  /// Largest finite cost among settled targets (seed eq. 4's max L), 0 when none.
  double max_target_cost() const;
  /// Whether compute() first checks that a target can be reached at all (a flood fill) before
  /// the search, and skips the search when none can; the results are the same either way. On by
  /// default; off only to compare.
  void set_reachability_check(bool on) { check_reachability_ = on; }
  /// Whether the search sorts every bucket of its queue before settling it (as it did before
  /// 2026-12-24) instead of only a bucket where a target may stop it; the results are the same
  /// either way. Off by default; on only to compare.
  void set_bucket_sorting(bool on) { sort_buckets_ = on; }

 private:
  struct MoveRules;  // the moves of a search (cost_map.cpp)
  /// Brings penalty_ and cramped_ up to the grid: only near the cells changed since they were
  /// derived, where the grid's change log says which (same results as deriving them anew).
  void refresh_derived(const OccupancyGrid& grid, const PathCostConfig& config);
  /// penalty_ again for the cells whose window holds a cell of `changed`.
  void update_penalties(const OccupancyGrid& grid, const PathCostConfig& config, const CellRect& changed);
  /// Dijkstra from start_ until `need` targets are settled (0 = exhaustion); a cramped cell is
  /// entered from a roomy one only within sqrt(start_reach2) cells of the start. Sets
  /// refused_near_start_ when it turned away from one within sqrt(watch_reach2) cells.
  void search(const OccupancyGrid& grid, const PathCostConfig& config, const std::vector<std::uint8_t>& targets,
              int need, double start_reach2, double watch_reach2);
  /// Whether a flood fill from start_ with the moves of compute()'s searches (the second one
  /// where the first would run it, reach2 its radius squared) meets a marked target. Where it
  /// does not, mark_ is set on exactly the cells the last search would reach, and
  /// refused_near_start_ is what compute()'s first search would set.
  bool reaches_a_target(const OccupancyGrid& grid, const std::vector<std::uint8_t>& targets, double reach2);
  /// Every cell unreachable, no target settled, for a grid of `cells` cells.
  void clear_costs(int cells);
  /// The exhaustive searches compute() skipped, run now that a reached cell's cost is wanted.
  void run_deferred();
  MoveRules move_rules(const OccupancyGrid& grid, double start_reach2, double watch_reach2) const;
  const std::vector<float>& penalties() const { return derived_source_ ? derived_source_->penalty_ : penalty_; }
  const std::vector<std::uint8_t>& cramped() const { return derived_source_ ? derived_source_->cramped_ : cramped_; }
  /// Whether penalty_ and cramped_ were derived with these terms (clearance_ included), for any stamp.
  bool derived_with_terms(const GridGeometry& geometry, const PathCostConfig& config) const;
  /// Whether penalty_ and cramped_ hold what grid and config derive (clearance_ included).
  bool derived_for(const OccupancyGrid& grid, const PathCostConfig& config) const;

  double clearance_ = 0.0;  // m
  const std::vector<std::uint8_t>* closed_ = nullptr;
  int start_ = -1;
  std::vector<double> cost_;
  std::vector<int> parent_;
  std::vector<float> penalty_;  // per-cell extra step cost
  std::vector<std::uint8_t> cramped_;  // per cell, 1 = nearer than clearance_ to an occupied cell
  std::vector<int> settled_targets_;
  std::vector<int> reached_;  // cells given a cost by the last search (reset by the next)
  bool refused_near_start_ = false;
  // the reachability check: mark_ is 1 on the cells of its last first-search fill (listed in
  // fill_) and 2 on the second search's further cells (extension_). The first fill is kept
  // (fill_kept_) for the grid, stamp, clearance and closed cells it was made with. A search that
  // reached no target and was not run (deferred_) runs on the kept grid and terms when a reached
  // cell's cost is wanted.
  bool check_reachability_ = true;
  std::vector<std::uint8_t> mark_;
  std::vector<int> fill_;
  std::vector<int> extension_;
  bool fill_kept_ = false;
  const OccupancyGrid* kept_grid_ = nullptr;
  std::uint64_t kept_stamp_ = 0;
  double kept_clearance_ = 0.0;
  bool kept_closed_applied_ = false;
  std::vector<std::uint8_t> kept_closed_;
  bool deferred_ = false;
  const OccupancyGrid* deferred_grid_ = nullptr;
  const std::vector<std::uint8_t>* deferred_closed_ = nullptr;
  std::uint64_t deferred_stamp_ = 0;
  PathCostConfig deferred_config_;
  double deferred_reach2_ = 0.0;
  // what penalty_ and cramped_ were derived from: the grid's stamp (0 = nothing yet) and the terms
  std::uint64_t derived_stamp_ = 0;
  GridGeometry derived_geometry_;
  int derived_inflate_cells_ = -1;
  double derived_proximity_weight_ = 0.0, derived_inflated_cost_ = 0.0, derived_clearance_ = 0.0;
  std::vector<CellRect> changes_;
  const CostMap* derived_source_ = nullptr;  // share_derived_cells_of
  // scratch reused between calls: summed-area tables ((W+1) x (H+1)) and the Dijkstra queue, a
  // ring of cost buckets as wide as the cheapest step (the costs and parents come out as a heap
  // settling cells in exact (cost, index) order would give them, see search())
  std::vector<std::int32_t> percent_sum_;
  std::vector<std::int32_t> occupied_sum_;
  std::vector<std::vector<std::pair<double, int>>> buckets_;
  std::vector<std::pair<double, int>> bucket_targets_;  // the targets of the bucket being settled
  std::vector<std::size_t> settled_in_;  // per cell, the bucket it was settled in by the last search
  bool sort_buckets_ = false;
};

}  // namespace explora

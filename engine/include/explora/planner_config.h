// The strategy part of a trial's configuration: what every strategy reads (replanning, frontier
// clusters, path costs, the no-progress rule) and the settings each registered strategy brings
// with its registration (planner.<key>.*), which this header does not name.
#pragma once

#include <string>

#include "explora/config_section.h"
#include "explora/cost_map.h"
#include "explora/validator.h"

namespace explora {

/// The defaults of the settings of every strategy registered now (register_planner).
SettingsList registered_strategy_settings();

struct PlannerConfig {
  std::string name = "nearest-frontier";  // strategy (explora list)
  double replanning_period = 15.0;  // s, a robot replans at least this often; typically 15
  int cluster_min_size = 6;         // cells, smallest frontier cluster that is a target; typically 6
  // s, a robot that gets no closer than no_progress_distance to where it was in this long gives
  // its goal up (the steering layer is caught in a local minimum, the footprint does not fit where
  // the inflated path goes, robots queue for one frontier); 0 = off; typically 30
  double no_progress_time = 30.0;
  double no_progress_distance = 0.5;  // m, the movement that counts as progress; typically 0.5
  double no_progress_backoff = 60.0;  // s, a goal given up is no target for this long, doubled at each further try; typically 60
  int no_progress_tries = 3;          // tries of one goal before the team abandons it for good; 1 = the first failure; typically 3
  // the place just ahead of a robot that made no progress (a reactive escape that stalled) is
  // closed to the team's paths for the same back-off, for good after no_progress_tries failures
  // there (explora/stalled_passages.h); false = not
  bool close_stalled_passages = true;
  // m, with a control grid of its own (grid.control_grid=plain beside anchored submaps) a robot's
  // path cell this near ahead that the control grid shows occupied is closed as a stall would be
  // (with close_stalled_passages), before the robot presses into what the planner's grid shows
  // open; 0 = off; typically 2
  double seen_blocked_distance = 2.0;
  PathCostConfig path_cost;
  SettingsList strategies = registered_strategy_settings();  // planner.cost_utility.*, planner.market.*, ...

  /// The settings a strategy registered (MarketConfig, visited as planner.market.*, say).
  template <class Config> Config& settings() { return strategies.get<Config>(); }
  template <class Config> const Config& settings() const { return strategies.get<Config>(); }

  template <class V> void visit(V& v) {
    v.field("name", name, "", "exploration strategy");
    v.field("replanning_period", replanning_period, "s", "longest time between two plans of a robot");
    v.field("cluster_min_size", cluster_min_size, "cells", "smallest frontier cluster that is a target");
    v.field("no_progress_time", no_progress_time, "s", "a robot that does not move no_progress_distance in this long gives its goal up (0 = off)");
    v.field("no_progress_distance", no_progress_distance, "m", "the movement that counts as progress toward a goal");
    v.field("no_progress_backoff", no_progress_backoff, "s", "a goal given up is no target for this long, doubled at each further try");
    v.field("no_progress_tries", no_progress_tries, "count", "tries of one goal before the team abandons it for good (1 = at the first failure)");
    v.field("close_stalled_passages", close_stalled_passages, "bool",
            "close the place just ahead of a robot that made no progress (or whose reactive escape stalled) to paths for the back-off, for good after no_progress_tries there");
    v.field("seen_blocked_distance", seen_blocked_distance, "m",
            "with a control grid beside anchored submaps, a path cell this near ahead that it shows occupied closes that place as a stall would (0 = off)");
    v.section("path_cost", path_cost);
    strategies.visit(v);
  }
  void validate(Validator& check) const;
};

}  // namespace explora

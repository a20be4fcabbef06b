// Configuration of the hybrid coordinated integrated strategy `hybrid` (reference 2.7, MRXT
// tec0): a reactive layer whose sources are limited to the robot's expected safe zone, and a
// deliberative exploration tree over gateways, frontier leaves and precise-pose leaves, switched
// by a two-threshold localisation hysteresis.
#pragma once

#include "explora/planners/reactive.h"
#include "explora/validator.h"

namespace explora {

struct HybridConfig {
  BehaviourGain avoid_obstacles{100.0, 0.2};  // repulsive, occupied cells; typically 100 / 0.2 m
  BehaviourGain go_to_frontier{2.0, 6.0};     // attractive, visible frontier cells; typically 2 / 6 m
  BehaviourGain go_to_unexplored{0.05, 8.0};  // attractive, visible unknown cells; typically 0.05 / 8 m
  BehaviourGain avoid_robots{0.25, 6.0};      // repulsive, teammates in the safe zone; typically 0.25 / 6 m
  BehaviourGain go_to_precise{3.0, 2.66};     // attractive, visible precise-pose cells; typically 3 / 2.66 m
  BehaviourGain go_to_goal{33.0, 10.0};       // attractive, the chosen gateway; typically 33 / 10 m
  double esz_radius = 8.0;        // m, radius of the robot's expected safe zone (reactive sources); typically 8
  int esz_dilation_cells = 2;     // cells, obstacle dilation of that zone; typically 2
  double tree_radius = 8.0;       // m, radius of each tree node's safe zone; typically 8
  int tree_dilation_cells = 2;    // cells, obstacle dilation of those zones; typically 2
  int min_frontier_length = 1;    // cells, smallest frontier cluster that is a leaf; typically 1
  int min_gateway_length = 5;     // cells, smallest gateway cluster that is a node; typically 5
  double utility_radius = 8.0;    // m, radius of a leaf's zone (no dilation) whose cells it counts; typically 8
  int planning_period = 15;       // steps between two builds of a robot's tree; typically 15 (7.5 s)
  int stop_after_zero_plans = 3;  // plans in a row with root value 0 before a robot waits (END: every robot); typically 3
  int max_tree_expansions = 400;  // gateway nodes expanded per tree at most (a guard); typically 400
  double threshold_high = 0.06;   // m^2, dispersion above which a robot is badly localised; typically 0.06
  double threshold_low = 0.02;    // m^2, dispersion below which it is well localised again; typically 0.02
  int precise_clear_cells = 7;    // cells, side of the square of precise poses cleared when badly localised; typically 7
  // factor on both thresholds when an excursion (well -> badly localised) taught the team's grid
  // less than excursion_min_gain: the robot cannot reach a frontier within them (a single robot
  // with an honest covariance); 1 = fixed thresholds (reference); typically 2
  double threshold_growth = 2.0;
  double excursion_min_gain = 2.0;  // m^2, newly known area below which an excursion made no progress; typically 2
  // s, a robot whose pose changed less than 0.1 m / 0.2 rad in this long is stalled (footprint
  // against a wall): it drops its target and replans; 0 = off (reference); typically 10
  double stall_time = 10.0;
  // s, longest a badly localised robot tries to get back to its precise poses; past it the robot
  // explores as a well-localised one until its dispersion falls below threshold_low (a single
  // EKF robot may never get back below it); 0 = no limit; typically 60
  double return_timeout = 60.0;
  // PLANNED: a Dijkstra path (planner.path_cost, with the clearance rule) to the chosen node,
  // followed by the path follower; false = the reference's go to goal + avoid obstacles straight
  // at it, which does not pass doors a little wider than the footprint; typically true
  bool planned_follows_path = true;
  // a tree of value 0 (nothing worth going to within its safe zones): PLANNED along a path to the
  // nearest frontier cluster of the whole grid, as reactive's escape, before the plan counts as a
  // zero plan; false = the reference (with planned_follows_path only); typically true
  bool nearest_frontier_beyond_tree = true;
  // m: a frontier cell that a robot had within this distance, in its laser's field of view and
  // line of sight on the grid, and that stayed a frontier, is no leaf, no reactive source and no
  // goal beyond the tree for the team from then on: the unknown cells it borders are the inside
  // of clutter no laser sees into (a real map's table legs, glimpsed corners), whose value trees
  // would chase for ever; 0 = the reference; typically 1
  double passed_frontier_radius = 1.0;
  // m^2: a frontier leaf that sees less unknown area than this within utility_radius has no value
  // (a pocket of a few cells inside clutter, or a corner glimpsed past a wall end, teaches the
  // grid nothing, yet its value kept trees chasing it); 0 = the reference; typically 0.25
  double min_leaf_unknown_area = 0.25;

  template <class V> void visit(V& v) {
    v.section("avoid_obstacles", avoid_obstacles);
    v.section("go_to_frontier", go_to_frontier);
    v.section("go_to_unexplored", go_to_unexplored);
    v.section("avoid_robots", avoid_robots);
    v.section("go_to_precise", go_to_precise);
    v.section("go_to_goal", go_to_goal);
    v.field("esz_radius", esz_radius, "m", "radius of the robot's expected safe zone");
    v.field("esz_dilation_cells", esz_dilation_cells, "cells", "obstacle dilation of the robot's safe zone");
    v.field("tree_radius", tree_radius, "m", "radius of each tree node's safe zone");
    v.field("tree_dilation_cells", tree_dilation_cells, "cells", "obstacle dilation of the tree's safe zones");
    v.field("min_frontier_length", min_frontier_length, "cells", "smallest frontier cluster that is a leaf");
    v.field("min_gateway_length", min_gateway_length, "cells", "smallest gateway cluster that is a node");
    v.field("utility_radius", utility_radius, "m", "radius of a leaf's zone");
    v.field("planning_period", planning_period, "steps", "steps between two tree builds of a robot");
    v.field("stop_after_zero_plans", stop_after_zero_plans, "count", "plans in a row with root value 0 before a robot waits; END when every robot does");
    v.field("max_tree_expansions", max_tree_expansions, "count", "gateway nodes expanded per tree at most");
    v.field("threshold_high", threshold_high, "m^2", "dispersion above which a robot is badly localised");
    v.field("threshold_low", threshold_low, "m^2", "dispersion below which a robot is well localised");
    v.field("precise_clear_cells", precise_clear_cells, "cells",
            "side of the square of precise poses cleared when badly localised");
    v.field("threshold_growth", threshold_growth, "factor",
            "both thresholds grow by it after an excursion that made no progress (1 = fixed, the reference)");
    v.field("excursion_min_gain", excursion_min_gain, "m^2",
            "newly known area below which an excursion made no progress");
    v.field("stall_time", stall_time, "s",
            "a robot that neither moves 0.1 m nor turns 0.2 rad in this long, or stays within 0.5 m for ten times "
            "this long however it turns, is stalled (0 = off)");
    v.field("return_timeout", return_timeout, "s",
            "longest a badly localised robot tries to return to precise poses (0 = no limit)");
    v.field("planned_follows_path", planned_follows_path, "",
            "PLANNED follows a Dijkstra path to the chosen node (false: go to goal + avoid obstacles)");
    v.field("nearest_frontier_beyond_tree", nearest_frontier_beyond_tree, "",
            "a tree of value 0 plans a path to the nearest frontier cluster of the grid before it counts as a zero plan");
    v.field("passed_frontier_radius", passed_frontier_radius, "m",
            "a frontier cell seen this near that stays one is no target for the team (0 = the reference)");
    v.field("min_leaf_unknown_area", min_leaf_unknown_area, "m^2",
            "a frontier leaf seeing less unknown area than this has no value (0 = the reference)");
  }
  void validate(Validator& check) const;
};

}  // namespace explora

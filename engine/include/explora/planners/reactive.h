// Configuration of the reactive behaviour-based strategy `reactive` (reference 2.3, MRXT tec1):
// Gaussian behaviour potentials on the controller's local window, a planned escape to the
// nearest frontier on a local minimum, and optionally the return to precise poses when badly
// localised (INTEGRATE_SLAM, off by default: the seed classes the method as non-integrated).
#pragma once

#include "explora/validator.h"

namespace explora {

/// One behaviour of the reactive layer: a weighted, min-max normalised sum of Gaussians.
struct BehaviourGain {
  double weight = 0.0;  // weight of the normalised field in the sum
  double sigma = 1.0;   // m, Gaussian width of each source

  template <class V> void visit(V& v) {
    v.field("weight", weight, "1", "weight of the normalised behaviour field");
    v.field("sigma", sigma, "m", "Gaussian width of each source cell");
  }
  void validate(Validator& check) const;
};

struct ReactiveConfig {
  BehaviourGain avoid_obstacles{100.0, 0.15};  // repulsive, occupied cells; typically 100 / 0.15 m
  BehaviourGain go_to_frontier{2.0, 6.0};      // attractive, frontier cells; typically 2 / 6 m
  BehaviourGain go_to_unexplored{0.0, 8.0};    // attractive, unknown cells; typically 0 (off) / 8 m
  BehaviourGain avoid_robots{0.25, 6.0};       // repulsive, teammates' estimated cells; typically 0.25 / 6 m
  BehaviourGain go_to_precise{1.0, 2.66};      // attractive, precise-pose cells; typically 1 / 2.66 m
  BehaviourGain go_to_goal{100.0, 15.0};       // attractive, the carrot of an escape path; typically 100 / 15 m
  double source_radius = 8.0;      // m, half side of the square around the robot whose cells are sources; typically 8
  int escape_cluster_min_size = 4; // cells, smallest frontier cluster an escape plans to; typically 4
  // the escape path is followed by the path follower (the controller's, as the deliberative
  // strategies' paths are): true; false = the reference's avoid obstacles + go to goal toward the
  // path's carrot, which on the whole Willow floor stalls at doors (5 robots, seed 1: 53 % vs 97 %)
  bool escape_follows_path = true;
  bool integrate_slam = false;     // return to precise poses when badly localised (tec1 ships true); typically false
  double threshold_high = 0.06;    // m^2, dispersion above which a robot is badly localised; typically 0.06
  double threshold_low = 0.02;     // m^2, dispersion below which it is well localised again; typically 0.02
  int precise_clear_cells = 7;     // cells, side of the square of precise poses cleared when badly localised; typically 7
  // s, a robot whose pose changed less than 0.1 m / 0.2 rad in this long is stalled (footprint
  // against a wall): treated as a local minimum, or its escape goal is dropped; 0 = off
  // (reference); typically 10
  double stall_time = 10.0;

  template <class V> void visit(V& v) {
    v.section("avoid_obstacles", avoid_obstacles);
    v.section("go_to_frontier", go_to_frontier);
    v.section("go_to_unexplored", go_to_unexplored);
    v.section("avoid_robots", avoid_robots);
    v.section("go_to_precise", go_to_precise);
    v.section("go_to_goal", go_to_goal);
    v.field("source_radius", source_radius, "m", "half side of the square of source cells around the robot");
    v.field("escape_cluster_min_size", escape_cluster_min_size, "cells",
            "smallest frontier cluster a local-minimum escape plans to");
    v.field("escape_follows_path", escape_follows_path, "",
            "follow an escape path with the path follower (false: avoid obstacles + go to goal)");
    v.field("integrate_slam", integrate_slam, "", "return to precise poses when badly localised");
    v.field("threshold_high", threshold_high, "m^2", "dispersion above which a robot is badly localised");
    v.field("threshold_low", threshold_low, "m^2", "dispersion below which a robot is well localised");
    v.field("precise_clear_cells", precise_clear_cells, "cells",
            "side of the square of precise poses cleared when badly localised");
    v.field("stall_time", stall_time, "s",
            "a robot that neither moves 0.1 m nor turns 0.2 rad in this long, or stays within 0.5 m for ten times "
            "this long however it turns, is stalled (0 = off)");
  }
  void validate(Validator& check) const;
};

}  // namespace explora

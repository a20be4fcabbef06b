// The exploration-strategy seam. One Planner object drives the whole team; it sees the team's
// estimate and map (never the truth), talks through Comms and tells each robot what to do.
// Strategies register by name, so one written outside the library works like a built-in one.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "explora/comms.h"
#include "explora/controller.h"
#include "explora/cost_map.h"
#include "explora/occupancy_grid.h"
#include "explora/planners/coordinated.h"
#include "explora/planners/cost_utility.h"
#include "explora/planners/hybrid.h"
#include "explora/planners/integrated.h"
#include "explora/planners/market.h"
#include "explora/planners/reactive.h"
#include "explora/slam.h"
#include "explora/validator.h"

namespace explora {

struct TrialConfig;

struct PlannerConfig {
  std::string name = "nearest-frontier";  // strategy (explora list)
  double replanning_period = 15.0;  // s, a robot replans at least this often; typically 15
  int cluster_min_size = 6;         // cells, smallest frontier cluster that is a target; typically 6
  // s, a robot that gets no closer than no_progress_distance to where it was in this long drops
  // its goal for good (the steering layer is caught in a local minimum, or the footprint does not
  // fit where the inflated path goes); 0 = off; typically 30
  double no_progress_time = 30.0;
  double no_progress_distance = 0.5;  // m, the movement that counts as progress; typically 0.5
  PathCostConfig path_cost;
  CostUtilityConfig cost_utility;
  CoordinatedConfig coordinated;
  MarketConfig market;
  ReactiveConfig reactive;
  IntegratedConfig integrated;
  HybridConfig hybrid;

  template <class V> void visit(V& v) {
    v.field("name", name, "", "exploration strategy");
    v.field("replanning_period", replanning_period, "s", "longest time between two plans of a robot");
    v.field("cluster_min_size", cluster_min_size, "cells", "smallest frontier cluster that is a target");
    v.field("no_progress_time", no_progress_time, "s", "a robot that does not move no_progress_distance in this long drops its goal for good (0 = off)");
    v.field("no_progress_distance", no_progress_distance, "m", "the movement that counts as progress toward a goal");
    v.section("path_cost", path_cost);
    v.section("cost_utility", cost_utility);
    v.section("coordinated", coordinated);
    v.section("market", market);
    v.section("reactive", reactive);
    v.section("integrated", integrated);
    v.section("hybrid", hybrid);
  }
  void validate(Validator& check) const;
};

/// One decision worth recording (plans with their scores, mode changes, messages, END).
struct Event {
  int step = 0;
  int robot = -1;  // -1 = the team
  std::string type;
  nlohmann::json data;
};

/// What a planner tells one robot for this step.
struct RobotDirective {
  enum class Mode { kIdle, kFollowPath, kVelocity };
  Mode mode = Mode::kIdle;
  std::vector<int> path;                            // kFollowPath: cells from the robot to the goal
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();   // world point of the current target
  bool has_goal = false;
  VelocityCommand velocity;                         // kVelocity: direct command (reactive strategies)
  std::string behaviour;                            // short label recorded per step ("explore", ...)
};

/// What a planner sees each step.
struct TeamView {
  int step = 0;
  double time = 0.0;  // s of simulated time
  const TrialConfig* config = nullptr;
  const OccupancyGrid* grid = nullptr;
  const TeamEstimate* estimate = nullptr;
  const std::vector<ControlOutput>* last_control = nullptr;  // per robot, from the previous step
};

class Planner {
 public:
  virtual ~Planner() = default;
  /// Updates `directives` (one per robot, kept between steps) and appends decisions to `events`.
  virtual void plan(const TeamView& view, Comms& comms, std::vector<RobotDirective>& directives,
                    std::vector<Event>& events) = 0;
  /// True once the team's exploration has ended (an END was issued).
  virtual bool finished() const = 0;
};

using PlannerFactory = std::function<std::unique_ptr<Planner>(const TrialConfig& config)>;

struct PlannerRegistration {
  std::string name;
  std::string description;
  PlannerFactory factory;
  /// Empty for strategies compiled into the program. A strategy defined at run time (in Python)
  /// gives a digest of its source: it joins the trial id (make_trial_id), so that an edited
  /// strategy's trials are not read back as the old one's.
  std::string source_hash = {};
};

/// Registers a strategy by name; a later registration under the same name replaces it.
void register_planner(PlannerRegistration registration);
/// Registered strategies, sorted by name.
std::vector<PlannerRegistration> planners();
/// The source_hash of the strategy registered under `name`; empty when it has none or no strategy
/// has that name.
std::string planner_source_hash(const std::string& name);
/// Builds the strategy named by config.planner.name; throws InputError for an unknown name.
std::unique_ptr<Planner> make_planner(const TrialConfig& config);

}  // namespace explora

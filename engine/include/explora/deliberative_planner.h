// The shared machinery of the deliberative strategies (reference 2.0): frontier clusters on the
// team's grid, a Dijkstra cost map per robot that keeps the footprint's clearance
// (explora/clearance.h), replanning every period / when the path is complete / when it is
// obstructed, and END when no robot finds a reachable target (a robot that finds none waits
// while a teammate has a goal; the reference ended at the first such robot). Beyond the reference, a
// goal a robot made no progress toward is retried after a back-off (planner.no_progress_*): a
// robot whose only targets left are such goals waits for their retry instead of ending the
// team's exploration, and only a goal that failed its last try is abandoned for good. The place
// just ahead of the stalled robot is closed to every path of the team for the same back-off, and
// for good after the same number of failures there (planner.close_stalled_passages): a door the
// grid shows wide enough but the footprint does not pass otherwise sends the robots at every
// frontier behind it in turn (a 0.55 m door: 33 goals failed over 1,300 s). A place closed for
// good that leaves a robot which finds no target no path back to its start (it came that way) is
// reopened once, and a team that ends with a robot so shut in is `stuck`, not done
// (stuck_reason()): `done` means no frontier reachable in the team's map, less the passages it
// failed at and needs for no way back (planners/start_reachability.h). A strategy only says
// which goal a robot takes; strategies written outside the library can derive from this too.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "explora/config.h"
#include "explora/cost_map.h"
#include "explora/frontier.h"
#include "explora/planner.h"
#include "explora/stalled_passages.h"

namespace explora {

class StartReachability;  // planners/start_reachability.h
class VisibleRegion;      // planners/visible_utility.h

class DeliberativePlanner : public Planner {
 public:
  explicit DeliberativePlanner(const TrialConfig& config);
  ~DeliberativePlanner() override;

  void plan(const TeamView& view, Comms& comms, std::vector<RobotDirective>& directives,
            std::vector<Event>& events) final;
  bool finished() const final { return finished_; }
  std::string stuck_reason() const final { return stuck_reason_; }
  bool awaits_retry(double time) const final;
  bool resume(int step) final;

 protected:
  /// A goal chosen for one robot, with the terms of its score (recorded with the plan event).
  struct Choice {
    int goal_cell = -1;
    double score = 0.0;
    nlohmann::json terms = nlohmann::json::object();
  };

  /// What a strategy sees when one robot replans.
  struct PlanContext {
    const TeamView& view;
    int robot;
    int robot_cell;
    const std::vector<FrontierCluster>& clusters;  // reachable or not, of the frontier less blacklisted cells
    CostMap& cost_map;                             // scratch: compute() it from robot_cell
    Comms& comms;
    std::vector<Event>& events;
    int thread = 0;  // the thread choose_goal() runs on (below view.threads), for scratch of its own
  };

  /// The goal for ctx.robot, or nothing when no target is reachable (the robot then waits while a
  /// teammate has a goal, else ends the team's exploration). The returned goal must be reachable
  /// in ctx.cost_map.
  virtual std::optional<Choice> choose_goal(PlanContext& ctx) = 0;
  /// Called with every delivered message other than END, before any robot plans this step.
  virtual void receive(int /*robot*/, const Message& /*message*/, const TeamView& /*view*/) {}
  /// Called once per step after receive() and before any robot plans (also on steps where no
  /// robot replans): per-step work such as auction countdowns. `replanning` lists the robots that
  /// will replan this step, in increasing order; a strategy may add robots to it.
  virtual void before_planning(const TeamView& /*view*/, Comms& /*comms*/, std::vector<int>& /*replanning*/,
                               std::vector<Event>& /*events*/) {}

  /// Whether choose_goal() for one robot reads nothing that another robot's choice in the same
  /// step writes, and neither sends messages nor records events: then the robots that replan in
  /// one step choose at once where the trial has threads (each on a cost map of its thread, which
  /// shares the derived cells of the first), with the same result as one after another.
  virtual bool chooses_independently() const { return false; }

  const TrialConfig& config() const { return config_; }
  /// Cells closed to paths (CostMap::set_closed) where robots stalled, this step, or nullptr when
  /// none; a strategy with cost maps of its own closes them there too.
  const std::vector<std::uint8_t>* closed_cells() const { return closed_; }
  /// The visible-region scratch of ctx's thread (the utility of cost-utility and integrated).
  VisibleRegion& visible_region(const PlanContext& ctx);
  /// A mask (one byte per cell) with the representatives of `clusters` set; reused scratch (built
  /// once a step for the clusters the robots plan with).
  const std::vector<std::uint8_t>& representative_mask(const std::vector<FrontierCluster>& clusters, int cells);

 private:
  struct RobotPlan {
    bool has_plan = false;
    double planned_at = -1e18;
    int goal_cell = -1;
    std::vector<int> path;
    Eigen::Vector2d progress_anchor = Eigen::Vector2d::Zero();  // estimated position when last progressing
    double progress_since = 0.0;                                // s
    double waiting_until = -1.0;  // s; while later, the robot waits (for a retry, or for what teammates reveal)
    bool waiting_for_retry = false;  // its wait ends at a retry of a goal given up or a passage's reopening
  };
  /// A goal given up for want of progress: no target until retry_at, abandoned for good after
  /// planner.no_progress_tries tries.
  struct GivenUp {
    int cell = -1;
    int tries = 0;
    double retry_at = 0.0;  // s
  };
  bool needs_replan(int robot, const TeamView& view) const;
  /// With a control grid apart from the planner's (GridConfig::control_grid): where a cell of
  /// robot's path within planner.seen_blocked_distance ahead is occupied in the control grid, closes
  /// that place as a stall (event PATH_BLOCKED) and drops the plan. True where it did.
  bool close_if_seen_blocked(int robot, const TeamView& view, std::vector<Event>& events);
  /// Records where `robot` stalled (planner.close_stalled_passages) into `data` (the event's).
  void record_stall(int robot, const TeamView& view, nlohmann::json& data);
  /// Records that `robot` made no progress toward goal_cell: a retry later, or the blacklist.
  void give_up(int robot, int goal_cell, const TeamView& view, std::vector<Event>& events);
  /// Takes the frontier cells near goals given up and not yet due for a retry out of cells.
  void remove_given_up(const GridGeometry& geometry, double time, std::vector<int>& cells) const;
  /// The earliest retry of a given-up goal (or reopening of a stall, `with_stalls`) after time,
  /// or a negative value when none is pending.
  double next_retry(double time, bool with_stalls) const;

  TrialConfig config_;
  bool finished_ = false;
  std::string stuck_reason_;  // set at the END where a robot was shut in
  int resumed_at_step_ = -1;  // END messages sent up to this step are void (resume())
  std::vector<RobotPlan> robots_;
  FrontierBlacklist blacklist_;  // around goals already reached, or abandoned after their last try
  std::vector<GivenUp> given_up_;
  StalledPassages stalls_;
  std::unique_ptr<StartReachability> starts_;  // whether a passage closed for good shuts a robot in
  const std::vector<std::uint8_t>* closed_ = nullptr;  // stalls_'s closed cells this step
  std::vector<std::uint8_t> mask_;
  const std::vector<FrontierCluster>* step_clusters_ = nullptr;  // plan()'s clusters, while it plans
  bool mask_of_step_clusters_ = false;                           // mask_ holds their representatives
  CostMap cost_map_;
  std::vector<std::unique_ptr<CostMap>> thread_cost_maps_;  // threads 1, 2, ... of chooses_independently()
  std::vector<std::unique_ptr<VisibleRegion>> visible_regions_;  // per thread
};

}  // namespace explora

// The market strategy's planner (reference 2.5), declared here so that tests can read the robots'
// target lists. Registered as "market" (market.cpp); the configuration is MarketConfig.
#pragma once

#include <vector>

#include "explora/deliberative_planner.h"
#include "explora/planners/market.h"
#include "planners/visible_utility.h"

namespace explora {

/// One entry of a robot's target list.
struct MarketTarget {
  int cell = -1;
  double utility = 0.0;  // U, at the last evaluation
  double cost = 0.0;     // C = L / max L, at the last evaluation
  double profit = 0.0;   // w_U U - w_C C (-1 at the robot's own cell)
  int auction_ends = 0;  // steps until this robot's auction of the target closes; 0 = none open
  int best_bidder = -1;  // open auction: the best offer so far (the auctioneer itself at first)
  double best_profit = 0.0;
  int bids = 0;
};

class MarketPlanner final : public DeliberativePlanner {
 public:
  explicit MarketPlanner(const TrialConfig& config);
  /// Robot r's target list.
  const std::vector<MarketTarget>& targets(int robot) const { return robots_[static_cast<std::size_t>(robot)].targets; }

 protected:
  void receive(int robot, const Message& message, const TeamView& view) override;
  void before_planning(const TeamView& view, Comms& comms, std::vector<int>& replanning,
                       std::vector<Event>& events) override;
  std::optional<Choice> choose_goal(PlanContext& ctx) override;

 private:
  struct AuctionCall {
    int auctioneer = -1;
    int cell = -1;
  };
  struct RobotState {
    std::vector<MarketTarget> targets;
    int goal_cell = -1;
    bool needs_frontiers = true;  // first plan, or the path was completed: look for new frontiers
    bool replan = false;          // a target arrived or the goal was given away
    std::vector<AuctionCall> calls;  // auctions heard this step, answered in before_planning
    std::vector<int> given_up;       // goals it made no progress to: never taken up again
    double checked_at = 0.0;         // s, when the progress to the goal was last checked
    double checked_cost = 0.0;       // path cost to the goal then
  };

  int robot_cell(const TeamView& view, int robot) const;
  bool same_frontier(const GridGeometry& geo, int a, int b) const;
  double profit(double utility, double cost, double path_cost) const;
  void answer_auctions(const TeamView& view, Comms& comms, int robot, const std::vector<FrontierCluster>& clusters);
  void remove_matching(const TeamView& view, int robot, int cell, const char* reason, std::vector<Event>* events);

  // planner.market.*, looked up once: same_frontier and profit run for every pair of targets
  const MarketConfig& market_;
  int n_;
  std::vector<RobotState> robots_;
  std::vector<Event> pending_events_;  // decisions taken in receive(), flushed in before_planning
  VisibleRegion region_;
  CostMap bid_map_;
  std::vector<std::uint8_t> mask_;
};

}  // namespace explora

// Market (reference 2.5, after Zlot et al. 2002). Each robot keeps a list of frontier targets and
// heads to the one of highest profit U - 0.5 C. Frontiers it finds when its list is empty or its
// path is complete are new targets: the first one of an empty list is taken directly, the others
// are auctioned (AUCTION x y profit). Robots answer with BID x y profit to the auctioneer within
// the window; when the window closes the auctioneer announces WINNER w x y profit, the winner
// keeps or adds the target and every other robot drops it, so each auctioned frontier ends in
// one list. Targets that become unreachable or whose utility falls to the minimum are dropped.
// Beyond the original tool: the auctioneer also announces its own wins (else a robot that lost the
// frontier earlier and found it again would keep a copy), bids answer at once instead of at the
// bidder's next plan (often after the window had closed), and targets match within a radius.
#include "planners/market_planner.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "explora/clearance.h"
#include "planners/builtin.h"
#include "planners/planning_radii.h"

namespace explora {

void MarketConfig::validate(Validator& check) const {
  check.ge("utility_weight", utility_weight, 0.0);
  check.ge("cost_weight", cost_weight, 0.0);
  check.gt("utility_radius", utility_radius, 0.0);
  check.ge("auction_steps", auction_steps, 1);
  check.in_range("min_utility", min_utility, 0.0, 1.0);
  check.ge("match_radius", match_radius, 0.0);
}

namespace {

nlohmann::json point(const GridGeometry& geo, int cell) {
  const Eigen::Vector2d c = geo.cell_center(cell);
  return {c.x(), c.y()};
}

}  // namespace

MarketPlanner::MarketPlanner(const TrialConfig& config)
    : DeliberativePlanner(config),
      market_(this->config().planner.settings<MarketConfig>()),
      n_(config.robots),
      robots_(static_cast<std::size_t>(config.robots)) {
  bid_map_.set_clearance(planning_clearance(config));
}

int MarketPlanner::robot_cell(const TeamView& view, int robot) const {
  const GridGeometry& geo = view.grid->geometry();
  const Pose2& p = view.estimate->poses[static_cast<std::size_t>(robot)];
  return geo.clamped_index_at(p.x, p.y);
}

bool MarketPlanner::same_frontier(const GridGeometry& geo, int a, int b) const {
  if (a == b) return true;
  const double r = market_.match_radius / geo.resolution;
  const double dx = geo.cell_x(a) - geo.cell_x(b), dy = geo.cell_y(a) - geo.cell_y(b);
  return dx * dx + dy * dy <= r * r;
}

double MarketPlanner::profit(double utility, double cost, double path_cost) const {
  const MarketConfig& mc = market_;
  // the robot's own cell is no destination
  return path_cost <= 0.0 ? -1.0 : mc.utility_weight * utility - mc.cost_weight * cost;
}

void MarketPlanner::remove_matching(const TeamView& view, int robot, int cell, const char* reason,
                                    std::vector<Event>* events) {
  const GridGeometry& geo = view.grid->geometry();
  RobotState& rs = robots_[static_cast<std::size_t>(robot)];
  std::erase_if(rs.targets, [&](const MarketTarget& t) {
    if (!same_frontier(geo, t.cell, cell)) return false;
    if (t.cell == rs.goal_cell) rs.replan = true;
    if (events) events->push_back(make_event(view.step, robot, "TARGET_DROP", {{"cell", point(geo, t.cell)}, {"reason", reason}}));
    return true;
  });
}

void MarketPlanner::receive(int robot, const Message& m, const TeamView& view) {
  const GridGeometry& geo = view.grid->geometry();
  RobotState& rs = robots_[static_cast<std::size_t>(robot)];
  const auto cell_of = [&](std::size_t i) { return geo.index_at(m.values[i], m.values[i + 1]); };
  if (m.type == "AUCTION" && m.values.size() >= 3) {
    const int cell = cell_of(0);
    if (cell >= 0) rs.calls.push_back({m.from, cell});
  } else if (m.type == "BID" && m.values.size() >= 3 && m.to == robot) {
    const int cell = cell_of(0);
    const double offer = m.values[2];
    for (MarketTarget& t : rs.targets)
      if (t.cell == cell && t.auction_ends > 0) {
        ++t.bids;
        // equal offers go to the lower-numbered robot, the same rule in every auction
        if (offer > t.best_profit || (offer == t.best_profit && m.from < t.best_bidder)) {
          t.best_profit = offer;
          t.best_bidder = m.from;
        }
      }
  } else if (m.type == "WINNER" && m.values.size() >= 4) {
    const int winner = static_cast<int>(m.values[0]);
    const int cell = cell_of(1);
    if (cell < 0) return;
    if (winner == robot) {
      const bool held = std::any_of(rs.targets.begin(), rs.targets.end(),
                                    [&](const MarketTarget& t) { return same_frontier(geo, t.cell, cell); });
      if (!held) {
        MarketTarget t;
        t.cell = cell;
        t.profit = m.values[3];
        rs.targets.push_back(t);
        rs.replan = true;  // a new target: evaluate it against the others
      }
      pending_events_.push_back(make_event(view.step, robot, "AUCTION_WON",
                                 {{"cell", point(geo, cell)}, {"auctioneer", m.from}, {"profit", m.values[3]}, {"added", !held}}));
    } else {
      remove_matching(view, robot, cell, "won by another robot", &pending_events_);
    }
  }
}

void MarketPlanner::answer_auctions(const TeamView& view, Comms& comms, int robot,
                                    const std::vector<FrontierCluster>& clusters) {
  RobotState& rs = robots_[static_cast<std::size_t>(robot)];
  const OccupancyGrid& grid = *view.grid;
  const GridGeometry& geo = grid.geometry();
  const MarketConfig& mc = market_;
  // the bidder normalises its cost as the auctioneer did: by the largest cost over the current
  // frontier targets, its own list and the auctioned cells
  mask_.assign(static_cast<std::size_t>(geo.size()), 0);
  for (const FrontierCluster& c : clusters) mask_[static_cast<std::size_t>(c.representative)] = 1;
  for (const MarketTarget& t : rs.targets) mask_[static_cast<std::size_t>(t.cell)] = 1;
  for (const AuctionCall& a : rs.calls) mask_[static_cast<std::size_t>(a.cell)] = 1;
  bid_map_.set_closed(closed_cells());
  bid_map_.compute(grid, robot_cell(view, robot), config().planner.path_cost, mask_, 0);
  const double max_cost = bid_map_.max_target_cost();
  for (const AuctionCall& a : rs.calls) {
    if (!bid_map_.reachable(a.cell)) continue;  // no bid for a target it cannot reach
    const double utility = visible_unknown_utility(region_, grid, a.cell, mc.utility_radius);
    const double path_cost = bid_map_.cost(a.cell);
    const double offer = profit(utility, max_cost > 0.0 ? path_cost / max_cost : 0.0, path_cost);
    const Eigen::Vector2d c = geo.cell_center(a.cell);
    comms.send({robot, a.auctioneer, "BID", {c.x(), c.y(), offer}, view.step});
  }
  rs.calls.clear();
}

void MarketPlanner::before_planning(const TeamView& view, Comms& comms, std::vector<int>& replanning,
                                    std::vector<Event>& events) {
  const GridGeometry& geo = view.grid->geometry();
  for (Event& e : pending_events_) events.push_back(std::move(e));
  pending_events_.clear();
  std::vector<FrontierCluster> clusters;  // found once, for the first robot with auctions to answer
  bool have_clusters = false;
  for (int r = 0; r < n_; ++r) {
    RobotState& rs = robots_[static_cast<std::size_t>(r)];
    // a target is done once reached (the base replans this robot)
    if (view.last_control && (*view.last_control)[static_cast<std::size_t>(r)].goal_reached && rs.goal_cell >= 0) {
      const int reached = rs.goal_cell;
      std::erase_if(rs.targets, [&](const MarketTarget& t) { return t.cell == reached; });
      rs.needs_frontiers = true;
    }
    if (!rs.calls.empty()) {
      if (!have_clusters) {
        clusters = cluster_frontiers(*view.grid, find_frontier_cells(*view.grid), config().planner.cluster_min_size);
        move_goals_out_of_cramped(*view.grid, bid_map_.clearance(), goal_blacklist_radius_cells(config()), clusters);
      }
      have_clusters = true;
      answer_auctions(view, comms, r, clusters);
    }
    // auctions count down every step and close when the window is over
    std::vector<int> lost;
    for (MarketTarget& t : rs.targets) {
      if (t.auction_ends <= 0 || --t.auction_ends > 0) continue;
      const Eigen::Vector2d c = geo.cell_center(t.cell);
      comms.send({r, -1, "WINNER", {static_cast<double>(t.best_bidder), c.x(), c.y(), t.best_profit}, view.step});
      events.push_back(make_event(view.step, r, "AUCTION_CLOSE",
                        {{"cell", point(geo, t.cell)}, {"winner", t.best_bidder}, {"profit", t.best_profit}, {"bids", t.bids}}));
      if (t.best_bidder != r) lost.push_back(t.cell);
    }
    for (int cell : lost) {
      if (cell == rs.goal_cell) rs.replan = true;
      std::erase_if(rs.targets, [cell](const MarketTarget& t) { return t.cell == cell; });
    }
    if (rs.replan) {
      replanning.push_back(r);
      rs.replan = false;
    }
  }
}

std::optional<MarketPlanner::Choice> MarketPlanner::choose_goal(PlanContext& ctx) {
  const OccupancyGrid& grid = *ctx.view.grid;
  const GridGeometry& geo = grid.geometry();
  const MarketConfig& mc = market_;
  RobotState& rs = robots_[static_cast<std::size_t>(ctx.robot)];

  // the frontiers are always in the search, for max L, and the list's targets with them
  mask_.assign(static_cast<std::size_t>(geo.size()), 0);
  for (const FrontierCluster& c : ctx.clusters) mask_[static_cast<std::size_t>(c.representative)] = 1;
  for (const MarketTarget& t : rs.targets) mask_[static_cast<std::size_t>(t.cell)] = 1;
  ctx.cost_map.compute(grid, ctx.robot_cell, config().planner.path_cost, mask_, 0);
  const double max_cost = ctx.cost_map.max_target_cost();
  const auto evaluate = [&](MarketTarget& t) {
    t.utility = visible_unknown_utility(region_, grid, t.cell, mc.utility_radius);
    const double path_cost = ctx.cost_map.cost(t.cell);
    t.cost = max_cost > 0.0 ? path_cost / max_cost : 0.0;
    t.profit = profit(t.utility, t.cost, path_cost);
  };

  // re-evaluate the list; drop what is out of reach or no longer worth it
  std::erase_if(rs.targets, [&](MarketTarget& t) {
    const char* reason = nullptr;
    if (!ctx.cost_map.reachable(t.cell)) {
      reason = "unreachable";
    } else {
      evaluate(t);
      if (t.utility <= mc.min_utility) reason = "low utility";
    }
    if (reason)
      ctx.events.push_back(make_event(ctx.view.step, ctx.robot, "TARGET_DROP", {{"cell", point(geo, t.cell)}, {"reason", reason}}));
    return reason != nullptr;
  });

  // a goal the robot got no nearer to over a whole replanning period (held in a local minimum of
  // the reactive layer beside a wall, say) is given up, as Yamauchi gives up frontiers not reached
  // in time; the original tool kept heading for it until the step cap
  const double now = ctx.view.time;
  if (rs.goal_cell >= 0 && now - rs.checked_at >= config().planner.replanning_period - 1e-9) {
    const double cost_now = ctx.cost_map.cost(rs.goal_cell);
    const bool stalled = ctx.cost_map.reachable(rs.goal_cell) &&
                         cost_now > rs.checked_cost - config().planner.path_cost.straight_cost;
    if (stalled && std::erase_if(rs.targets, [&](const MarketTarget& t) { return t.cell == rs.goal_cell; }) > 0) {
      ctx.events.push_back(make_event(ctx.view.step, ctx.robot, "TARGET_DROP", {{"cell", point(geo, rs.goal_cell)}, {"reason", "no progress"}}));
      rs.given_up.push_back(rs.goal_cell);
      rs.needs_frontiers = true;
    }
    rs.checked_at = now;
    rs.checked_cost = cost_now;
  }

  // new frontiers are looked for only when the list ran dry or the path was completed
  if (rs.needs_frontiers || rs.targets.empty()) {
    std::vector<MarketTarget> found;
    for (const FrontierCluster& c : ctx.clusters) {
      const int cell = c.representative;
      if (!ctx.cost_map.reachable(cell)) continue;
      const bool held = std::any_of(rs.targets.begin(), rs.targets.end(),
                                    [&](const MarketTarget& t) { return same_frontier(geo, t.cell, cell); });
      const bool given_up = std::any_of(rs.given_up.begin(), rs.given_up.end(),
                                        [&](int g) { return same_frontier(geo, g, cell); });
      if (held || given_up) continue;
      MarketTarget t;
      t.cell = cell;
      evaluate(t);
      if (t.utility > mc.min_utility) found.push_back(t);
    }
    std::stable_sort(found.begin(), found.end(),
                     [](const MarketTarget& a, const MarketTarget& b) { return a.profit > b.profit; });
    for (MarketTarget& t : found) {
      // the first target of an empty list is taken without an auction
      if (!rs.targets.empty()) {
        t.auction_ends = mc.auction_steps;
        t.best_bidder = ctx.robot;
        t.best_profit = t.profit;
        const Eigen::Vector2d c = geo.cell_center(t.cell);
        ctx.comms.send({ctx.robot, -1, "AUCTION", {c.x(), c.y(), t.profit}, ctx.view.step});
        ctx.events.push_back(make_event(ctx.view.step, ctx.robot, "AUCTION_OPEN",
                              {{"cell", point(geo, t.cell)}, {"profit", t.profit}, {"closes", ctx.view.step + mc.auction_steps}}));
      }
      rs.targets.push_back(t);
    }
    rs.needs_frontiers = false;
  }

  // the most profitable target; ties go to the one listed first
  const MarketTarget* best = nullptr;
  for (const MarketTarget& t : rs.targets)
    if (!best || t.profit > best->profit) best = &t;
  if (!best) {
    rs.goal_cell = -1;
    return std::nullopt;
  }
  if (best->cell != rs.goal_cell) {
    rs.checked_at = now;
    rs.checked_cost = ctx.cost_map.cost(best->cell);
  }
  rs.goal_cell = best->cell;
  return Choice{best->cell,
                best->profit,
                {{"utility", best->utility},
                 {"cost", best->cost},
                 {"path_cost", ctx.cost_map.cost(best->cell)},
                 {"in_auction", best->auction_ends > 0},
                 {"targets", rs.targets.size()}}};
}

PlannerRegistration market_registration() {
  return {"market",
          "auctions of frontier targets between the robots, each heading to its most profitable "
          "target (Zlot et al. 2002); reference 2.5",
          [](const TrialConfig& config) { return std::make_unique<MarketPlanner>(config); },
          {},
          "market",
          std::make_shared<SettingsOf<MarketConfig>>()};
}

}  // namespace explora

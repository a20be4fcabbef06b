// Hybrid coordinated integrated exploration (reference 2.7, MRXT tec0). Every planning period a
// robot builds an exploration tree: the root is a gateway node at its cell; a gateway node is
// expanded (best first by accumulated cost) over its expected safe zone less the cells already
// processed, keeping the part connected to the node; its children are the gateway clusters of
// that part and, as leaves, its frontier clusters (well localised) or its precise-pose clusters
// (badly localised). A leaf is worth iPoints / cost^2 (unknown, or precise, cells visible within
// utility_radius); a gateway the best of its children over (teammates in its zone + 1); each root
// child is multiplied by d^2 to every teammate in the root's zone. The best root child sets the
// state: a gateway -> PLANNED (go to goal + avoid obstacles), a frontier leaf -> EXPLORE (avoid
// obstacles, avoid robots, go to frontier, go to unexplored), a precise leaf -> ACT_LOC (avoid
// obstacles + go to precise poses). The reactive sources are only the cells of the robot's own
// safe zone. After stop_after_zero_plans plans in a row with root value 0 a robot waits (stands,
// and plans every period) while a teammate's tree still has value; the team ends (END) when no
// robot's has. The reference ends at the first robot: on a whole floor a robot's place decides
// what its tree reaches, so that ended teams with much of the building left to the others.
//
// Beyond the reference: PLANNED follows a Dijkstra path to the chosen node with the path
// follower (planned_follows_path; the clearance rule of explora/clearance.h, and a node in a
// cramped cell is reached at the nearest roomy cell within the blacklist's radius; a node no path
// reaches, or toward which the robot makes no progress (planner.no_progress_*), is dropped). And (each recorded as an event): a local minimum in EXPLORE or ACT_LOC turns
// to PLANNED toward the chosen leaf, and one in PLANNED replans at once; a badly localised robot
// whose tree finds no precise pose worth going to plans as a well-localised one (it must not end
// the team's exploration for want of precise poses); an excursion that taught the grid nothing
// before the robot became badly localised raises its thresholds (AdaptiveLocalisation).
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <queue>

#include "explora/clearance.h"
#include "explora/config.h"
#include "explora/cost_map.h"
#include "explora/frontier.h"
#include "explora/planner.h"
#include "explora/planners/hybrid.h"
#include "planners/behaviours.h"
#include "planners/builtin.h"
#include "planners/hysteresis.h"
#include "planners/safe_zone.h"
#include "planners/visible_utility.h"
#include "planners/planning_radii.h"
#include "grid_line_of_sight.h"

namespace explora {

void HybridConfig::validate(Validator& check) const {
  const std::pair<const char*, const BehaviourGain*> gains[] = {
      {"avoid_obstacles", &avoid_obstacles}, {"go_to_frontier", &go_to_frontier},
      {"go_to_unexplored", &go_to_unexplored}, {"avoid_robots", &avoid_robots},
      {"go_to_precise", &go_to_precise}, {"go_to_goal", &go_to_goal}};
  for (const auto& [name, gain] : gains) {
    auto sub = check.nested(name);
    gain->validate(sub);
  }
  check.gt("esz_radius", esz_radius, 0.0);
  check.ge("esz_dilation_cells", esz_dilation_cells, 0);
  check.gt("tree_radius", tree_radius, 0.0);
  check.ge("tree_dilation_cells", tree_dilation_cells, 0);
  check.ge("min_frontier_length", min_frontier_length, 1);
  check.ge("min_gateway_length", min_gateway_length, 1);
  check.gt("utility_radius", utility_radius, 0.0);
  check.ge("planning_period", planning_period, 1);
  check.ge("stop_after_zero_plans", stop_after_zero_plans, 1);
  check.ge("max_tree_expansions", max_tree_expansions, 1);
  check.gt("threshold_low", threshold_low, 0.0);
  check.require(threshold_high >= threshold_low, "threshold_high", Validator::str(threshold_high),
                "must be >= threshold_low (" + Validator::str(threshold_low) + ")");
  check.ge("precise_clear_cells", precise_clear_cells, 1);
  check.ge("threshold_growth", threshold_growth, 1.0);
  check.ge("excursion_min_gain", excursion_min_gain, 0.0);
  check.ge("stall_time", stall_time, 0.0);
  check.ge("return_timeout", return_timeout, 0.0);
  check.ge("passed_frontier_radius", passed_frontier_radius, 0.0);
  check.ge("min_leaf_unknown_area", min_leaf_unknown_area, 0.0);
}

namespace {

enum class State { kExplore, kPlanned, kActLoc };
enum class NodeType { kGateway, kFrontier, kPrecise };

const char* state_name(State s) {
  switch (s) {
    case State::kExplore: return "explore";
    case State::kPlanned: return "planned";
    case State::kActLoc: return "act-loc";
  }
  return "?";
}
const char* node_name(NodeType t) {
  switch (t) {
    case NodeType::kGateway: return "gateway";
    case NodeType::kFrontier: return "frontier";
    case NodeType::kPrecise: return "precise";
  }
  return "?";
}

// free, with an unknown and no occupied cell in the 3x3 neighbourhood (reference 1.6)
bool is_frontier(const OccupancyGrid& grid, int c) {
  const GridGeometry& g = grid.geometry();
  const std::uint8_t* st = grid.states().data();
  if (st[c] != static_cast<std::uint8_t>(CellState::kFree)) return false;
  const int x = g.cell_x(c), y = g.cell_y(c);
  bool unknown = false;
  for (int ny = y - 1; ny <= y + 1; ++ny)
    for (int nx = x - 1; nx <= x + 1; ++nx) {
      if (!g.in_bounds(nx, ny)) continue;
      const std::uint8_t s = st[g.index(nx, ny)];
      if (s == static_cast<std::uint8_t>(CellState::kOccupied)) return false;
      unknown = unknown || s == static_cast<std::uint8_t>(CellState::kUnknown);
    }
  return unknown;
}

class HybridPlanner final : public Planner {
 public:
  explicit HybridPlanner(const TrialConfig& config) : config_(config) {
    cost_map_.set_clearance(planning_clearance(config));
    const HybridConfig& hc = config_.planner.settings<HybridConfig>();
    for (int r = 0; r < config.robots; ++r)
      robots_.push_back(RobotState{State::kExplore, -1, -1000000, 0, true,
                                   {hc.threshold_low, hc.threshold_high, hc.threshold_growth, min_gain_cells(hc, config)},
                                   {}, {}, {}, 0.0, false});
  }

  bool finished() const override { return finished_; }
  bool resume(int step) override {
    if (!finished_) return false;
    finished_ = false;
    resumed_at_step_ = step;
    // every robot builds a tree at the next step, and one more with root value 0 ends the team
    const int stop_after = config_.planner.settings<HybridConfig>().stop_after_zero_plans;
    for (RobotState& s : robots_) {
      s.replan = true;
      s.zero_plans = std::max(0, stop_after - 1);
    }
    return true;
  }

  void plan(const TeamView& view, Comms& comms, std::vector<RobotDirective>& directives,
            std::vector<Event>& events) override {
    const int n = static_cast<int>(robots_.size());
    for (int r = 0; r < n && !finished_; ++r)
      for (const Message& m : comms.inbox(r))
        if (m.type == "END") finished_ = finished_ || m.sent_step > resumed_at_step_;
    const HybridConfig& hc = config_.planner.settings<HybridConfig>();
    const OccupancyGrid& grid = *view.grid;
    const GridGeometry& g = grid.geometry();
    if (hc.passed_frontier_radius > 0.0)
      for (int r = 0; r < n; ++r) mark_passed_frontiers(grid, view.estimate->poses[r], hc.passed_frontier_radius);
    for (int r = 0; r < n && !finished_; ++r) {
      RobotState& s = robots_[r];
      const Pose2& pose = view.estimate->poses[r];
      const int cell = robot_cell(g, pose);
      if (s.precise.mask().empty()) s.precise.reset(g);
      const double disp = pose_dispersion(view.estimate->pose_covariances[r]);
      const AdaptiveLocalisation::Change change = s.localisation.update(disp, grid.known_cells());
      const double area_per_cell = g.resolution * g.resolution;
      if (change == AdaptiveLocalisation::Change::kRaised) {
        events.push_back(make_event(view.step, r, "THRESHOLDS_RAISED",
                                    {{"dispersion", disp}, {"excursion_gain_m2", s.localisation.last_excursion_gain() * area_per_cell},
                                     {"scale", s.localisation.scale()}, {"threshold_low", s.localisation.low()},
                                     {"threshold_high", s.localisation.high()}}));
      } else if (change != AdaptiveLocalisation::Change::kNone) {
        const bool badly = s.localisation.badly_localised();
        nlohmann::json data = {{"badly_localised", badly}, {"dispersion", disp},
                               {"threshold", badly ? s.localisation.high() : s.localisation.low()}};
        if (badly) data["excursion_gain_m2"] = s.localisation.last_excursion_gain() * area_per_cell;
        events.push_back(make_event(view.step, r, "LOCALISATION", data));
        s.replan = true;
        s.badly_since = view.time;
        s.gave_up_return = false;
      }
      s.precise.update(cell, disp, s.localisation.low(), s.localisation.high(), hc.precise_clear_cells);
      if (hc.return_timeout > 0.0 && s.localisation.badly_localised() && !s.gave_up_return &&
          view.time - s.badly_since >= hc.return_timeout) {
        events.push_back(make_event(view.step, r, "RETURN_GIVEN_UP", {{"dispersion", disp}, {"after_s", view.time - s.badly_since}}));
        s.gave_up_return = true;
        s.replan = true;
      }
      const bool was_waiting = s.zero_plans >= hc.stop_after_zero_plans;
      if (was_waiting) s.stall.reset();  // standing on purpose
      if (!was_waiting && s.stall.stalled(pose, view.time, hc.stall_time)) {
        events.push_back(make_event(view.step, r, "STALLED", {{"state", state_name(s.state)}}));
        if (s.target >= 0) s.dropped.push_back(s.target);
        s.replan = true;
      }
      if (s.replan || view.step - s.planned_step >= hc.planning_period) {
        if (!build_and_choose(view, r, cell, events)) {
          const int stop_after = hc.stop_after_zero_plans;
          if (std::all_of(robots_.begin(), robots_.end(), [&](const RobotState& q) { return q.zero_plans >= stop_after; })) {
            comms.send({r, -1, "END", {}, view.step});
            events.push_back(make_event(view.step, r, "END", {{"reason", "root value 0 on consecutive plans, every robot"}}));
            finished_ = true;
            break;
          }
          if (!was_waiting)
            events.push_back(make_event(view.step, r, "WAITING", {{"reason", "root value 0 on consecutive plans; teammates exploring"}}));
        }
      }
      if (s.zero_plans >= hc.stop_after_zero_plans) {
        directives[r] = RobotDirective{};  // waits for what its teammates reveal
        s.following = false;
        continue;
      }
      act(view, r, pose, cell, directives[r], events);
    }
    if (finished_)
      for (auto& d : directives) d = RobotDirective{};
  }

 private:
  struct RobotState {
    State state;
    int target;        // cell of the chosen root child
    int planned_step;  // step of the last tree
    int zero_plans;    // consecutive plans with root value 0
    bool replan;
    AdaptiveLocalisation localisation;
    PrecisePoseMap precise;
    StallWatch stall;
    std::vector<int> dropped;  // targets it stalled on: not chosen again
    double badly_since;        // s, when it last became badly localised
    bool gave_up_return;       // return_timeout passed: explores although badly localised
    std::vector<int> path = {};  // PLANNED with planned_follows_path: cells to the target
    int path_target = -1;        // the target that path was planned to; -1 = none yet
    bool following = false;  // followed a path last step
    bool beyond_tree = false;  // the target is the nearest frontier beyond a tree of value 0
    Eigen::Vector2d progress_at = Eigen::Vector2d::Zero();  // where it was when it last made progress
    double progress_since = 0.0;                            // s, and when
  };
  struct Node {
    NodeType type;
    int cell;
    int parent;
    double cost;  // cells, accumulated Euclidean distance from the root
    int size;     // cells of its cluster
    double value = 0.0;
    int points = 0;          // leaves: iPoints
    int robots_in_zone = 0;  // gateways
    bool expanded = false;
  };

  static int min_gain_cells(const HybridConfig& hc, const TrialConfig& config) {
    const double cell_area = config.grid.resolution * config.grid.resolution;
    return static_cast<int>(std::ceil(hc.excursion_min_gain / cell_area));
  }

  static int robot_cell(const GridGeometry& g, const Pose2& pose) {
    return g.clamped_index_at(pose.x, pose.y);
  }

  void set_state(const TeamView& view, int r, State to, const char* reason, std::vector<Event>& events) {
    RobotState& s = robots_[r];
    if (s.state == to) return;
    events.push_back(make_event(view.step, r, "MODE", {{"from", state_name(s.state)}, {"to", state_name(to)}, {"reason", reason}}));
    s.state = to;
  }

  // builds the tree over the robot's map; false after stop_after_zero_plans with root value 0
  bool build_and_choose(const TeamView& view, int r, int cell, std::vector<Event>& events) {
    const HybridConfig& hc = config_.planner.settings<HybridConfig>();
    RobotState& s = robots_[r];
    s.replan = false;
    s.planned_step = view.step;
    s.path_target = -1;  // a new tree: a new path, on the grid of now
    bool badly = s.localisation.badly_localised() && !s.gave_up_return;
    build_tree(view, r, cell, badly);
    std::size_t best = choose_root_child(r);
    if (badly && (best == 0 || nodes_[best].value <= 0.0)) {
      events.push_back(make_event(view.step, r, "TREE_FALLBACK", {{"reason", "no precise pose worth returning to"}}));
      badly = false;
      build_tree(view, r, cell, badly);
      best = choose_root_child(r);
    }
    const double root_value = nodes_[0].value;
    nlohmann::json children = nlohmann::json::array();
    int gateways = 0, frontiers = 0, precise = 0, expanded = 0;
    const GridGeometry& g = view.grid->geometry();
    for (std::size_t k = 0; k < nodes_.size(); ++k) {
      const Node& nd = nodes_[k];
      gateways += nd.type == NodeType::kGateway && k > 0;
      frontiers += nd.type == NodeType::kFrontier;
      precise += nd.type == NodeType::kPrecise;
      expanded += nd.expanded;
      if (nd.parent == 0 && children.size() < 12) {
        const Eigen::Vector2d p = g.cell_center(nd.cell);
        children.push_back({{"type", node_name(nd.type)}, {"at", {p.x(), p.y()}}, {"cost", nd.cost},
                            {"value", nd.value}, {"size", nd.size}});
      }
    }
    nlohmann::json tree = {{"nodes", nodes_.size()}, {"gateways", gateways}, {"frontier_leaves", frontiers},
                           {"precise_leaves", precise}, {"expanded", expanded}, {"root_value", root_value},
                           {"root_robots", nodes_[0].robots_in_zone}, {"badly_localised", badly},
                           {"root_children", std::move(children)}};
    // a best child of value 0 is no goal: the root's value then comes from children the robot gave
    // up on (choose_root_child skips them), and driving to a node of no value only took it away
    // from them until the next tree chose them again (on the whole Willow floor a quarter of the
    // last 10,000 s of plans of a trial that reached the step cap)
    const bool worth_going = best != 0 && nodes_[best].value > 0.0;
    if (!worth_going && hc.planned_follows_path && hc.nearest_frontier_beyond_tree) {
      if (const int goal = nearest_frontier_goal(view, r, cell); goal >= 0) {
        s.zero_plans = 0;
        s.target = goal;
        s.beyond_tree = true;
        const Eigen::Vector2d gp = g.cell_center(goal);
        events.push_back(make_event(view.step, r, "PLAN",
                          {{"goal", {gp.x(), gp.y()}}, {"score", 0.0},
                           {"terms", {{"type", "nearest frontier beyond the tree"}, {"cost", cost_map_.cost(goal)}}},
                           {"tree", std::move(tree)}}));
        set_state(view, r, State::kPlanned, "tree value 0: nearest frontier", events);
        return true;
      }
    }
    if (!worth_going) {
      ++s.zero_plans;
      events.push_back(make_event(view.step, r, "PLAN",
                        {{"goal", nullptr}, {"score", 0.0}, {"terms", {{"zero_plans", s.zero_plans}}}, {"tree", std::move(tree)}}));
      s.target = -1;
      set_state(view, r, State::kExplore, "root value 0", events);
      return s.zero_plans < config_.planner.settings<HybridConfig>().stop_after_zero_plans;
    }
    s.zero_plans = 0;
    s.beyond_tree = false;
    const Node& b = nodes_[best];
    s.target = b.cell;
    const Eigen::Vector2d gp = g.cell_center(b.cell);
    events.push_back(make_event(view.step, r, "PLAN",
                      {{"goal", {gp.x(), gp.y()}},
                       {"score", b.value},
                       {"terms", {{"type", node_name(b.type)}, {"cost", b.cost}, {"points", b.points}, {"size", b.size},
                                  {"robots_in_zone", b.robots_in_zone}}},
                       {"tree", std::move(tree)}}));
    const State to = b.type == NodeType::kGateway ? State::kPlanned
                     : b.type == NodeType::kFrontier ? State::kExplore
                                                     : State::kActLoc;
    set_state(view, r, to, "plan", events);
    return true;
  }

  void build_tree(const TeamView& view, int r, int cell, bool badly) {
    const HybridConfig& hc = config_.planner.settings<HybridConfig>();
    const OccupancyGrid& grid = *view.grid;
    const GridGeometry& g = grid.geometry();
    const double res = g.resolution;
    geometry_ = g;
    const int tree_r = static_cast<int>(std::lround(hc.tree_radius / res));
    nodes_.clear();
    nodes_.push_back({NodeType::kGateway, cell, -1, 0.0, 1});
    if (processed_.size() != static_cast<std::size_t>(g.size())) processed_.assign(static_cast<std::size_t>(g.size()), 0);
    ++processed_gen_;
    if (processed_gen_ == 0) {
      std::fill(processed_.begin(), processed_.end(), 0);
      processed_gen_ = 1;
    }
    const std::uint32_t done = processed_gen_;
    using Item = std::pair<double, int>;  // (cost, node): ties by creation order
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    open.push({0.0, 0});
    int expansions = 0;
    const PrecisePoseMap& pp = robots_[r].precise;
    while (!open.empty() && expansions < hc.max_tree_expansions) {
      const int k = open.top().second;
      open.pop();
      ++expansions;
      nodes_[static_cast<std::size_t>(k)].expanded = true;
      const int node_cell = nodes_[static_cast<std::size_t>(k)].cell;
      zone_.compute(grid, node_cell, tree_r, hc.tree_dilation_cells);
      // teammates in the zone discount this gateway
      int robots_in = 0;
      for (int o = 0; o < static_cast<int>(robots_.size()); ++o)
        if (o != r && zone_.contains(robot_cell(g, view.estimate->poses[o]))) ++robots_in;
      nodes_[static_cast<std::size_t>(k)].robots_in_zone = robots_in;
      // the filter: zone cells not yet processed, connected (4-neighbours) to the node
      filter_.clear();
      ++filter_gen_;
      if (filter_gen_ == 0 || in_filter_.size() != processed_.size()) {
        in_filter_.assign(processed_.size(), 0);
        filter_gen_ = 1;
      }
      filter_.push_back(node_cell);
      in_filter_[static_cast<std::size_t>(node_cell)] = filter_gen_;
      for (std::size_t head = 0; head < filter_.size(); ++head) {
        const int c = filter_[head];
        const int x = g.cell_x(c), y = g.cell_y(c);
        const int nb[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
        for (const auto& q : nb) {
          if (!g.in_bounds(q[0], q[1])) continue;
          const int nc = g.index(q[0], q[1]);
          if (in_filter_[static_cast<std::size_t>(nc)] == filter_gen_ || processed_[static_cast<std::size_t>(nc)] == done ||
              !zone_.contains(nc))
            continue;
          in_filter_[static_cast<std::size_t>(nc)] = filter_gen_;
          filter_.push_back(nc);
        }
      }
      const double parent_cost = nodes_[static_cast<std::size_t>(k)].cost;
      const int px = g.cell_x(node_cell), py = g.cell_y(node_cell);
      auto add_children = [&](const std::vector<int>& cells, int min_size, NodeType type) {
        for (const CellCluster& c : cluster_cells(g, cells, min_size, cluster_scratch_, cluster_gen_)) {
          const double d = std::hypot(g.cell_x(c.representative) - px, g.cell_y(c.representative) - py);
          nodes_.push_back({type, c.representative, k, parent_cost + d, static_cast<int>(c.cells.size())});
          if (type == NodeType::kGateway) open.push({nodes_.back().cost, static_cast<int>(nodes_.size()) - 1});
        }
      };
      // gateway clusters in the filter (the node's own cell is no gateway of its own zone)
      gateway_cells_.clear();
      zone_.gateways(grid, gateway_cells_);
      std::erase_if(gateway_cells_, [&](int c) { return in_filter_[static_cast<std::size_t>(c)] != filter_gen_ || c == node_cell; });
      add_children(gateway_cells_, hc.min_gateway_length, NodeType::kGateway);
      leaf_cells_.clear();
      for (int c : filter_)
        if (badly ? pp.precise(c) : is_frontier(grid, c) && !passed(c)) leaf_cells_.push_back(c);
      add_children(leaf_cells_, badly ? 1 : hc.min_frontier_length, badly ? NodeType::kPrecise : NodeType::kFrontier);
      for (int c : filter_) processed_[static_cast<std::size_t>(c)] = done;
    }

    // values, children before parents (a child is created after its parent)
    const int util_r = static_cast<int>(std::lround(hc.utility_radius / res));
    const double min_leaf_cells = hc.min_leaf_unknown_area / (res * res);
    std::vector<double> best_child(nodes_.size(), 0.0);
    for (std::size_t k = nodes_.size(); k-- > 0;) {
      Node& nd = nodes_[k];
      if (nd.type == NodeType::kGateway) {
        nd.value = best_child[k] / (nd.robots_in_zone + 1.0);
      } else {
        if (badly) {
          int count = 0;
          region_.for_each_visible(grid, nd.cell, util_r, [&](int c) { count += pp.precise(c); });
          nd.points = count;
        } else {
          nd.points = region_.count_unknown(grid, nd.cell, util_r);
          if (nd.points < min_leaf_cells) nd.points = 0;
        }
        const double cost = std::max(nd.cost, 1.0);
        nd.value = nd.points / (cost * cost);
      }
      if (nd.parent >= 0 && nd.parent != 0)
        best_child[static_cast<std::size_t>(nd.parent)] = std::max(best_child[static_cast<std::size_t>(nd.parent)], nd.value);
    }
    // coordination at the root: each root child times d^2 (cells^2) to every teammate in the root's zone
    zone_.compute(grid, cell, tree_r, hc.tree_dilation_cells);
    double root_best = 0.0;
    for (std::size_t k = 1; k < nodes_.size(); ++k) {
      Node& nd = nodes_[k];
      if (nd.parent != 0) continue;
      for (int o = 0; o < static_cast<int>(robots_.size()); ++o) {
        if (o == r) continue;
        const int oc = robot_cell(g, view.estimate->poses[o]);
        if (!zone_.contains(oc)) continue;
        const double dx = g.cell_x(oc) - g.cell_x(nd.cell), dy = g.cell_y(oc) - g.cell_y(nd.cell);
        nd.value *= dx * dx + dy * dy;
      }
      root_best = std::max(root_best, nd.value);
    }
    nodes_[0].value = root_best / (nodes_[0].robots_in_zone + 1.0);
  }

  // the root child of highest value (first on ties), 0 when none; targets the robot stalled on
  // (within the goal tolerance + 1 cells) are skipped
  std::size_t choose_root_child(int r) const {
    const GridGeometry& g = geometry_;
    const double radius = goal_blacklist_radius_cells(config_);
    std::size_t best = 0;
    for (std::size_t k = 1; k < nodes_.size(); ++k) {
      if (nodes_[k].parent != 0 || (best != 0 && nodes_[k].value <= nodes_[best].value)) continue;
      if (!near_any(g, robots_[r].dropped, nodes_[k].cell, radius)) best = k;
    }
    return best;
  }

  // the frontier cells within radius (m) of the robot, in the laser's field of view and with no
  // occupied cell on the grid line to them: seen up close, so a frontier that stays one borders
  // what no laser reaches
  void mark_passed_frontiers(const OccupancyGrid& grid, const Pose2& pose, double radius) {
    const GridGeometry& g = grid.geometry();
    if (passed_.size() != static_cast<std::size_t>(g.size())) passed_.assign(static_cast<std::size_t>(g.size()), 0);
    const int cx = g.world_to_cell_x(pose.x), cy = g.world_to_cell_y(pose.y);
    if (!g.in_bounds(cx, cy)) return;
    const double rc = radius / g.resolution;
    const int reach = static_cast<int>(std::ceil(rc));
    const double half_fov = 0.5 * (config_.laser.angle_max_deg - config_.laser.angle_min_deg) * M_PI / 180.0;
    const double mid = pose.theta + 0.5 * (config_.laser.angle_max_deg + config_.laser.angle_min_deg) * M_PI / 180.0;
    for (int y = std::max(0, cy - reach); y <= std::min(g.height - 1, cy + reach); ++y)
      for (int x = std::max(0, cx - reach); x <= std::min(g.width - 1, cx + reach); ++x) {
        const int c = g.index(x, y);
        if (passed_[static_cast<std::size_t>(c)] || std::hypot(x - cx, y - cy) > rc || !borders_unknown(grid, c)) continue;
        if ((x != cx || y != cy) && std::abs(wrap_angle(std::atan2(y - cy, x - cx) - mid)) > half_fov) continue;
        if (grid_line_of_sight(grid, cx, cy, x, y)) passed_[static_cast<std::size_t>(c)] = 1;
      }
  }

  // a free cell with an unknown one among its 8 neighbours: a frontier cell by either definition
  // (the tree's, which also wants no occupied neighbour, and the grid's)
  static bool borders_unknown(const OccupancyGrid& grid, int c) {
    const GridGeometry& g = grid.geometry();
    const std::uint8_t* st = grid.states().data();
    if (st[c] != kFreeCell) return false;
    const int x = g.cell_x(c), y = g.cell_y(c);
    for (int ny = std::max(0, y - 1); ny <= std::min(g.height - 1, y + 1); ++ny)
      for (int nx = std::max(0, x - 1); nx <= std::min(g.width - 1, x + 1); ++nx)
        if (st[g.index(nx, ny)] == kUnknownCell) return true;
    return false;
  }

  bool passed(int cell) const { return !passed_.empty() && passed_[static_cast<std::size_t>(cell)] != 0; }

  // whether `cell` lies within `radius` cells of one of `cells`
  static bool near_any(const GridGeometry& g, const std::vector<int>& cells, int cell, double radius) {
    return std::any_of(cells.begin(), cells.end(), [&](int c) {
      return std::hypot(g.cell_x(c) - g.cell_x(cell), g.cell_y(c) - g.cell_y(cell)) <= radius;
    });
  }

  void act(const TeamView& view, int r, const Pose2& pose, int cell, RobotDirective& d, std::vector<Event>& events) {
    const HybridConfig& hc = config_.planner.settings<HybridConfig>();
    const ControllerConfig& cc = config_.controller;
    const OccupancyGrid& grid = *view.grid;
    const GridGeometry& g = grid.geometry();
    RobotState& s = robots_[r];
    d = RobotDirective{};
    d.mode = RobotDirective::Mode::kVelocity;
    if (s.target >= 0) {
      d.goal = g.cell_center(s.target);
      d.has_goal = true;
    }
    if (s.state == State::kPlanned && s.target >= 0 &&
        (g.cell_center(s.target) - pose.position()).norm() <= cc.goal_tolerance_cells * g.resolution) {
      s.replan = true;  // the gateway is reached: a new tree next step
      s.following = false;
      // a frontier beyond the tree reached while still a frontier would be chosen for ever, by
      // every robot (its cells the laser cannot see): left out for the team
      if (s.beyond_tree) reached_beyond_tree_.push_back(s.target), s.beyond_tree = false;
      d.behaviour = state_name(s.state);
      return;
    }
    if (s.state == State::kPlanned && s.target >= 0 && hc.planned_follows_path) {
      if (!s.following) s.progress_at = pose.position(), s.progress_since = view.time;
      follow_path_to_target(view, r, cell, pose, d, events);
      s.following = d.mode == RobotDirective::Mode::kFollowPath;
      return;
    }
    s.following = false;
    field_.reset(g, pose, cc.window_cells);
    obstacles_.clear();
    occupied_near_window(view.local_grid(), field_.center_x(), field_.center_y(), field_.half(), hc.avoid_obstacles.sigma, obstacles_);
    field_.add(obstacles_, hc.avoid_obstacles, false);
    if (s.state == State::kPlanned && s.target >= 0) {
      field_.add(std::vector<Eigen::Vector2d>{g.cell_center(s.target)}, hc.go_to_goal, true);
    } else {
      // sources: only the cells of the robot's own expected safe zone
      esz_.compute(grid, cell, static_cast<int>(std::lround(hc.esz_radius / g.resolution)), hc.esz_dilation_cells);
      if (s.state == State::kActLoc) {
        sources_.clear();
        for (int c : esz_.cells())
          if (s.precise.precise(c)) sources_.push_back(c);
        field_.add(sources_, hc.go_to_precise, true);
      } else {
        sources_.clear();
        unknown_.clear();
        for (int c : esz_.cells()) {
          if (grid.state(c) == CellState::kUnknown) unknown_.push_back(c);
          else if (is_frontier(grid, c) && !passed(c)) sources_.push_back(c);
        }
        field_.add(sources_, hc.go_to_frontier, true);
        field_.add(unknown_, hc.go_to_unexplored, true);
        points_.clear();
        for (int o = 0; o < static_cast<int>(robots_.size()); ++o)
          if (o != r && esz_.contains(robot_cell(g, view.estimate->poses[o])))
            points_.push_back(view.estimate->poses[o].position());
        field_.add(points_, hc.avoid_robots, false);
      }
    }
    const Steering steering = field_.steer(cc.local_minimum_cells2);
    const Eigen::Vector2d toward = s.target >= 0 ? Eigen::Vector2d(g.cell_center(s.target) - pose.position())
                                                 : Eigen::Vector2d::Zero();
    if (steering.local_minimum) {
      if (s.state == State::kPlanned || s.target < 0) {
        s.replan = true;
      } else {
        set_state(view, r, State::kPlanned, "local minimum", events);
      }
    }
    d.velocity = command_for(steering, pose, toward, cc, config_.robot.v_max, config_.robot.w_max);
    d.behaviour = state_name(s.state);
  }

  // the goal cell of the frontier cluster of the whole grid nearest along a path (the clearance
  // rule; cramped goals moved), leaving out the robot's dropped targets and the team's goals
  // beyond a tree reached; -1 when none is reached
  int nearest_frontier_goal(const TeamView& view, int r, int cell) {
    const OccupancyGrid& grid = *view.grid;
    const GridGeometry& g = grid.geometry();
    const double radius = goal_blacklist_radius_cells(config_);
    std::vector<int> frontier = find_frontier_cells(grid);
    std::erase_if(frontier, [this](int c) { return passed(c); });
    std::vector<FrontierCluster> clusters =
        cluster_frontiers(grid, frontier, config_.planner.settings<HybridConfig>().min_frontier_length);
    move_goals_out_of_cramped(grid, cost_map_.clearance(), radius, clusters);
    target_mask_.assign(static_cast<std::size_t>(g.size()), 0);
    int marked = 0;
    for (const FrontierCluster& c : clusters)
      if (!near_any(g, robots_[r].dropped, c.representative, radius) &&
          !near_any(g, reached_beyond_tree_, c.representative, radius))
        target_mask_[static_cast<std::size_t>(c.representative)] = 1, ++marked;
    if (marked == 0) return -1;
    cost_map_.compute(grid, cell, config_.planner.path_cost, target_mask_, 1);
    return cost_map_.settled_targets().empty() ? -1 : cost_map_.settled_targets().front();
  }

  // PLANNED along a path: planned once per tree and target, to the target cell or, where it is
  // cramped, to the nearest roomy free cell within the blacklist's radius of it
  void follow_path_to_target(const TeamView& view, int r, int cell, const Pose2& pose, RobotDirective& d,
                             std::vector<Event>& events) {
    const OccupancyGrid& grid = *view.grid;
    const GridGeometry& g = grid.geometry();
    RobotState& s = robots_[r];
    d.behaviour = state_name(s.state);
    if (s.path_target != s.target) {
      s.path_target = s.target;
      s.path.clear();
      target_mask_.assign(static_cast<std::size_t>(g.size()), 0);
      int marked = 0;
      if (!is_cramped(grid, s.target, cost_map_.clearance())) {
        target_mask_[static_cast<std::size_t>(s.target)] = 1, marked = 1;
      } else {
        const double radius = goal_blacklist_radius_cells(config_);
        const int reach = static_cast<int>(std::ceil(radius));
        const int tx = g.cell_x(s.target), ty = g.cell_y(s.target);
        for (int y = std::max(0, ty - reach); y <= std::min(g.height - 1, ty + reach); ++y)
          for (int x = std::max(0, tx - reach); x <= std::min(g.width - 1, tx + reach); ++x) {
            const int c = g.index(x, y);
            if (std::hypot(x - tx, y - ty) <= radius && grid.state(c) == CellState::kFree &&
                !is_cramped(grid, c, cost_map_.clearance()))
              target_mask_[static_cast<std::size_t>(c)] = 1, ++marked;
          }
      }
      if (marked > 0) {
        cost_map_.compute(grid, cell, config_.planner.path_cost, target_mask_, 1);
        if (!cost_map_.settled_targets().empty()) s.path = cost_map_.path_to(cost_map_.settled_targets().front());
      }
      if (s.path.empty()) {
        // no path keeps the clearance to it: not chosen again, a new tree next step
        const Eigen::Vector2d at = g.cell_center(s.target);
        events.push_back(make_event(view.step, r, "UNREACHABLE", {{"goal", {at.x(), at.y()}}}));
        s.dropped.push_back(s.target);
        s.target = -1;
        s.replan = true;
        d = RobotDirective{};
        return;
      }
    }
    if ((g.cell_center(s.path.back()) - pose.position()).norm() <=
        config_.controller.goal_tolerance_cells * g.resolution) {
      s.replan = true;  // the path's end is reached: a new tree next step
      if (s.beyond_tree) reached_beyond_tree_.push_back(s.target), s.beyond_tree = false;  // as above
      return;
    }
    // the deliberative strategies' no-progress rule (planner.no_progress_*), over the paths of
    // consecutive trees: a robot that bumps back and forth at an obstacle moves enough to keep the
    // stall watch quiet, but gets nowhere; its target is dropped
    const PlannerConfig& pc = config_.planner;
    if ((pose.position() - s.progress_at).norm() > pc.no_progress_distance) {
      s.progress_at = pose.position();
      s.progress_since = view.time;
    } else if (pc.no_progress_time > 0.0 && view.time - s.progress_since >= pc.no_progress_time) {
      const Eigen::Vector2d at = g.cell_center(s.target);
      events.push_back(make_event(view.step, r, "NO_PROGRESS", {{"goal", {at.x(), at.y()}}, {"after_s", view.time - s.progress_since}}));
      s.dropped.push_back(s.target);
      s.target = -1;
      s.replan = true;
      d = RobotDirective{};
      return;
    }
    d.mode = RobotDirective::Mode::kFollowPath;
    d.path = s.path;
  }

  TrialConfig config_;
  bool finished_ = false;
  int resumed_at_step_ = -1;  // END messages sent up to this step are void (resume())
  std::vector<RobotState> robots_;
  CostMap cost_map_;
  std::vector<std::uint8_t> target_mask_;
  std::vector<int> reached_beyond_tree_;  // goals beyond a tree reached while still frontiers
  std::vector<std::uint8_t> passed_;      // frontier cells a robot saw up close (passed_frontier_radius)
  std::vector<Node> nodes_;
  GridGeometry geometry_;
  SafeZone zone_, esz_;
  VisibleRegion region_;
  std::vector<std::uint32_t> processed_, in_filter_, cluster_scratch_;
  std::uint32_t processed_gen_ = 0, filter_gen_ = 0, cluster_gen_ = 0;
  std::vector<int> filter_, gateway_cells_, leaf_cells_;
  BehaviourField field_;
  std::vector<int> obstacles_, sources_, unknown_;
  std::vector<Eigen::Vector2d> points_;
};

}  // namespace

PlannerRegistration hybrid_registration() {
  return {"hybrid",
          "reactive layer in the visible safe zone, exploration tree over gateways, frontiers and precise poses, "
          "localisation hysteresis; reference 2.7",
          [](const TrialConfig& config) { return std::make_unique<HybridPlanner>(config); },
          {},
          "hybrid",
          std::make_shared<SettingsOf<HybridConfig>>()};
}

}  // namespace explora

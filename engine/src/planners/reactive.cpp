// Reactive behaviour-based exploration (reference 2.3, MRXT tec1): each robot follows the
// behaviour potentials of its local window (avoid obstacles + avoid robots + go to frontier, and
// go to unexplored when weighted), with the sources of a square around it. On a local minimum it
// plans a Dijkstra path to the nearest frontier cluster and follows it (the escape: with the path
// follower, or as the reference with avoid obstacles + go to goal), then resumes. With
// integrate_slam, a badly localised robot returns to its precise poses (go to precise poses +
// avoid obstacles) until well localised again; a local minimum while returning plans to the
// nearest precise pose. No path to a frontier: the robot waits a replanning period while a
// teammate still explores (beyond the reference: its place may be the reason), and the team ends
// when no robot reaches one.
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "explora/config.h"
#include "explora/clearance.h"
#include "explora/cost_map.h"
#include "explora/frontier.h"
#include "explora/planner.h"
#include "explora/planners/reactive.h"
#include "explora/stalled_passages.h"
#include "planners/behaviours.h"
#include "planners/builtin.h"
#include "planners/hysteresis.h"
#include "planners/planning_radii.h"
#include "planners/start_reachability.h"

namespace explora {

void BehaviourGain::validate(Validator& check) const {
  check.ge("weight", weight, 0.0);
  check.gt("sigma", sigma, 0.0);
}

void ReactiveConfig::validate(Validator& check) const {
  const std::pair<const char*, const BehaviourGain*> gains[] = {
      {"avoid_obstacles", &avoid_obstacles}, {"go_to_frontier", &go_to_frontier},
      {"go_to_unexplored", &go_to_unexplored}, {"avoid_robots", &avoid_robots},
      {"go_to_precise", &go_to_precise}, {"go_to_goal", &go_to_goal}};
  for (const auto& [name, gain] : gains) {
    auto sub = check.nested(name);
    gain->validate(sub);
  }
  check.gt("source_radius", source_radius, 0.0);
  check.ge("escape_cluster_min_size", escape_cluster_min_size, 1);
  check.gt("threshold_low", threshold_low, 0.0);
  check.require(threshold_high >= threshold_low, "threshold_high", Validator::str(threshold_high),
                "must be >= threshold_low (" + Validator::str(threshold_low) + ")");
  check.ge("precise_clear_cells", precise_clear_cells, 1);
  check.ge("stall_time", stall_time, 0.0);
}

namespace {

enum class Mode { kExploring, kReturning, kEscaping, kReturningEscape };

const char* mode_name(Mode m) {
  switch (m) {
    case Mode::kExploring: return "explore";
    case Mode::kReturning: return "return";
    case Mode::kEscaping: return "escape";
    case Mode::kReturningEscape: return "return-escape";
  }
  return "?";
}

class ReactivePlanner final : public Planner {
 public:
  explicit ReactivePlanner(const TrialConfig& config)
      : config_(config),
        stalls_(config.robot.passage_radius(), config.planner.no_progress_backoff, config.planner.no_progress_tries),
        starts_(config.robot.passage_radius(), planning_clearance(config), config.planner.path_cost) {
    const ReactiveConfig& rc = config_.planner.settings<ReactiveConfig>();
    for (int r = 0; r < config.robots; ++r)
      robots_.push_back({Mode::kExploring, {}, -1, 0.0, {rc.threshold_low, rc.threshold_high}, {}, {}, -1.0, false});
    cost_map_.set_clearance(planning_clearance(config));
  }

  bool finished() const override { return finished_; }
  std::string stuck_reason() const override { return stuck_reason_; }
  bool awaits_retry(double time) const override {
    return !finished_ && std::any_of(robots_.begin(), robots_.end(), [time](const RobotState& s) {
             return s.waiting_for_reopening && s.waiting_until > time;
           });
  }

  bool resume(int step) override {
    if (!finished_ || !stuck_reason_.empty()) return false;
    finished_ = false;
    resumed_at_step_ = step;
    for (RobotState& s : robots_) {
      s.waiting_until = -1.0;
      s.waiting_for_reopening = false;
      s.planned_at = -1e18;  // an escape plans again at once
    }
    return true;
  }

  void plan(const TeamView& view, Comms& comms, std::vector<RobotDirective>& directives,
            std::vector<Event>& events) override {
    const int n = static_cast<int>(robots_.size());
    for (int r = 0; r < n && !finished_; ++r)
      for (const Message& m : comms.inbox(r))
        if (m.type == "END") finished_ = finished_ || m.sent_step > resumed_at_step_;
    if (finished_) {
      for (auto& d : directives) d = RobotDirective{};
      return;
    }
    starts_.remember_starts(view);
    const ReactiveConfig& rc = config_.planner.settings<ReactiveConfig>();
    const OccupancyGrid& grid = *view.grid;
    const GridGeometry& g = grid.geometry();
    frontier_cells_ = find_frontier_cells(grid);
    clusters_valid_ = false;

    for (int r = 0; r < n; ++r) {
      RobotState& s = robots_[r];
      const Pose2& pose = view.estimate->poses[r];
      const int cell = robot_cell(g, pose);
      // localisation: hysteresis and precise poses (only when integrated with SLAM)
      if (rc.integrate_slam) {
        if (s.precise.mask().empty()) s.precise.reset(g);
        const double disp = pose_dispersion(view.estimate->pose_covariances[r]);
        s.precise.update(cell, disp, rc.threshold_low, rc.threshold_high, rc.precise_clear_cells);
        if (s.localisation.update(disp)) {
          const bool badly = s.localisation.badly_localised();
          events.push_back(make_event(view.step, r, "LOCALISATION",
                            {{"badly_localised", badly}, {"dispersion", disp},
                             {"threshold", badly ? rc.threshold_high : rc.threshold_low}}));
          set_mode(view, r, badly ? Mode::kReturning : Mode::kExploring, badly ? "badly localised" : "well localised",
                   events);
        }
      }

      RobotDirective& d = directives[r];
      if (view.time < s.waiting_until) {
        d = RobotDirective{};  // stands: it reached no frontier while a teammate explores
        continue;
      }
      const bool stalled = s.stall.stalled(pose, view.time, rc.stall_time);
      if (stalled) {
        nlohmann::json data = {{"mode", mode_name(s.mode)}};
        // an escape stalled on its path: the place ahead is closed to the team's escapes, as the
        // deliberative strategies' stalled passages (planner.close_stalled_passages)
        if ((s.mode == Mode::kEscaping || s.mode == Mode::kReturningEscape) && config_.planner.close_stalled_passages)
          stalls_.record(g, s.path, pose.position(), view.time, data);
        events.push_back(make_event(view.step, r, "STALLED", std::move(data)));
      }
      if (s.mode == Mode::kEscaping || s.mode == Mode::kReturningEscape) {
        const bool reached =
            !s.path.empty() && (g.cell_center(s.path.back()) - pose.position()).norm() <=
                                   config_.controller.goal_tolerance_cells * g.resolution;
        if (reached) {
          if (s.mode == Mode::kEscaping) blacklist_.add(g, s.path.back(), goal_blacklist_radius_cells(config_));
          set_mode(view, r, s.mode == Mode::kEscaping ? Mode::kExploring : Mode::kReturning, "escape complete", events);
        } else if (stalled || obstructed(grid, s.path) ||
                   view.time - s.planned_at >= config_.planner.replanning_period - 1e-9) {
          // a goal the robot cannot get to is not planned to again
          if (stalled && s.mode == Mode::kEscaping && !s.path.empty())
            blacklist_.add(g, s.path.back(), goal_blacklist_radius_cells(config_)), clusters_valid_ = false;
          const Escape escape = plan_escape(view, comms, r, cell, s.mode == Mode::kReturningEscape, events);
          if (escape == Escape::kTeamEnds) break;
          if (escape == Escape::kWaiting) {
            d = RobotDirective{};
            continue;
          }
        }
      }
      if (s.mode == Mode::kExploring || s.mode == Mode::kReturning) {
        const Steering steering = reactive_steering(view, r, pose, s.mode == Mode::kReturning);
        if (!steering.local_minimum && !stalled) {
          s.stranded = false;  // it has frontiers around it
          d = RobotDirective{};
          d.mode = RobotDirective::Mode::kVelocity;
          d.velocity = unicycle_law(pose, steering.direction, config_.controller, config_.robot.v_max, config_.robot.w_max);
          d.behaviour = mode_name(s.mode);
          continue;
        }
        const bool returning = s.mode == Mode::kReturning;
        set_mode(view, r, returning ? Mode::kReturningEscape : Mode::kEscaping, stalled ? "stalled" : "local minimum",
                 events);
        const Escape escape = plan_escape(view, comms, r, cell, returning, events);
        if (escape == Escape::kTeamEnds) break;
        if (escape == Escape::kWaiting) {
          d = RobotDirective{};
          continue;
        }
      }
      d = RobotDirective{};
      d.goal = g.cell_center(s.path.back());
      d.has_goal = true;
      d.behaviour = mode_name(s.mode);
      if (rc.escape_follows_path) {
        d.mode = RobotDirective::Mode::kFollowPath;
        d.path = s.path;
        continue;
      }
      // escaping, as the reference: the path with avoid obstacles + go to goal toward its carrot
      const Eigen::Vector2d carrot = choose_carrot(view.local_grid(), pose, s.path, config_.controller, config_.robot.passage_radius());
      field_.reset(g, pose, config_.controller.window_cells);
      obstacles_.clear();
      occupied_near_window(view.local_grid(), field_.center_x(), field_.center_y(), field_.half(), rc.avoid_obstacles.sigma, obstacles_);
      field_.add(obstacles_, rc.avoid_obstacles, false);
      field_.add(std::vector<Eigen::Vector2d>{carrot}, rc.go_to_goal, true);
      const Steering steering = field_.steer(config_.controller.local_minimum_cells2);
      d.mode = RobotDirective::Mode::kVelocity;
      d.velocity = command_for(steering, pose, carrot - pose.position(), config_.controller, config_.robot.v_max,
                               config_.robot.w_max);
    }
    if (finished_)
      for (auto& dd : directives) dd = RobotDirective{};
  }

 private:
  struct RobotState {
    Mode mode;
    std::vector<int> path;
    int goal_cell;
    double planned_at;
    LocalisationHysteresis localisation;
    PrecisePoseMap precise;
    StallWatch stall;
    double waiting_until;  // s: stands until then (no frontier reached, a teammate exploring)
    bool stranded;         // its last escape found no frontier
    bool waiting_for_reopening = false;  // its wait ends when a passage closed after stalls reopens
  };
  enum class Escape { kPlanned, kWaiting, kTeamEnds };

  static int robot_cell(const GridGeometry& g, const Pose2& pose) {
    return g.clamped_index_at(pose.x, pose.y);
  }

  static bool obstructed(const OccupancyGrid& grid, const std::vector<int>& path) {
    for (int c : path)
      if (grid.state(c) == CellState::kOccupied) return true;
    return false;
  }

  void set_mode(const TeamView& view, int r, Mode to, const char* reason, std::vector<Event>& events) {
    RobotState& s = robots_[r];
    if (s.mode == to) return;
    events.push_back(make_event(view.step, r, "MODE", {{"from", mode_name(s.mode)}, {"to", mode_name(to)}, {"reason", reason}}));
    s.mode = to;
  }

  // the behaviours of the exploring / returning modes over the square of source cells
  Steering reactive_steering(const TeamView& view, int r, const Pose2& pose, bool returning) {
    const ReactiveConfig& rc = config_.planner.settings<ReactiveConfig>();
    const OccupancyGrid& grid = *view.grid;
    const GridGeometry& g = grid.geometry();
    field_.reset(g, pose, config_.controller.window_cells);
    const int cx = field_.center_x(), cy = field_.center_y();
    const int half_side = static_cast<int>(std::lround(rc.source_radius / g.resolution));
    const int x0 = cx - half_side, x1 = cx + half_side, y0 = cy - half_side, y1 = cy + half_side;
    auto inside = [&](int c) {
      const int x = g.cell_x(c), y = g.cell_y(c);
      return x >= x0 && x <= x1 && y >= y0 && y <= y1;
    };
    obstacles_.clear();
    occupied_near_window(view.local_grid(), cx, cy, field_.half(), rc.avoid_obstacles.sigma, obstacles_);
    field_.add(obstacles_, rc.avoid_obstacles, false);
    if (returning) {
      sources_.clear();
      robots_[r].precise.cells_in(x0, y0, x1, y1, sources_);
      field_.add(sources_, rc.go_to_precise, true);
      return field_.steer(config_.controller.local_minimum_cells2);
    }
    sources_.clear();
    for (int c : frontier_cells_)
      if (inside(c)) sources_.push_back(c);
    field_.add(sources_, rc.go_to_frontier, true);
    if (rc.go_to_unexplored.weight > 0.0) {
      sources_.clear();
      for (int y = std::max(0, y0); y <= std::min(g.height - 1, y1); ++y)
        for (int x = std::max(0, x0); x <= std::min(g.width - 1, x1); ++x)
          if (grid.state(g.index(x, y)) == CellState::kUnknown) sources_.push_back(g.index(x, y));
      field_.add(sources_, rc.go_to_unexplored, true);
    }
    points_.clear();
    for (int o = 0; o < static_cast<int>(robots_.size()); ++o) {
      if (o == r) continue;
      const Pose2& p = view.estimate->poses[o];
      if (std::abs(p.x - pose.x) <= rc.source_radius && std::abs(p.y - pose.y) <= rc.source_radius)
        points_.push_back(p.position());
    }
    field_.add(points_, rc.avoid_robots, false);
    return field_.steer(config_.controller.local_minimum_cells2);
  }

  // a Dijkstra path to the nearest frontier cluster (or precise pose). None: the robot waits while
  // a teammate is not stranded (the frontiers beyond a passage too tight from where it stands may
  // be the others'), and the team ends when every robot is.
  Escape plan_escape(const TeamView& view, Comms& comms, int r, int cell, bool to_precise, std::vector<Event>& events) {
    const ReactiveConfig& rc = config_.planner.settings<ReactiveConfig>();
    const OccupancyGrid& grid = *view.grid;
    const GridGeometry& g = grid.geometry();
    RobotState& s = robots_[r];
    mask_.assign(static_cast<std::size_t>(g.size()), 0);
    int targets = 0;
    if (to_precise) {
      for (int c = 0; c < g.size(); ++c)
        if (s.precise.precise(c) && c != cell) mask_[static_cast<std::size_t>(c)] = 1, ++targets;
    }
    if (targets == 0) {
      if (to_precise) set_mode(view, r, Mode::kEscaping, "no precise pose", events);
      to_precise = false;
      if (!clusters_valid_) {
        // a goal reached while still a frontier would be chosen forever: its cells are left out
        std::vector<int> frontier = frontier_cells_;
        blacklist_.remove_from(frontier);
        clusters_ = cluster_frontiers(grid, frontier, rc.escape_cluster_min_size);
        move_goals_out_of_cramped(grid, cost_map_.clearance(), goal_blacklist_radius_cells(config_), clusters_);
        clusters_valid_ = true;
      }
      for (const auto& c : clusters_) mask_[static_cast<std::size_t>(c.representative)] = 1, ++targets;
    }
    const int goal = [&] {
      if (targets == 0) return -1;
      cost_map_.set_closed(stalls_.closed(g, view.time));
      cost_map_.compute(grid, cell, config_.planner.path_cost, mask_, 1);
      return cost_map_.settled_targets().empty() ? -1 : cost_map_.settled_targets().front();
    }();
    // shut in by a passage closed for good on its way back: it reopens after a back-off (waited for below)
    if (goal < 0 && targets > 0) starts_.reopen_what_shuts_in(stalls_, view, r, events);
    if (goal < 0) {
      s.stranded = true;
      s.path.clear();
      // a passage closed for a while may hide the targets left: wait for it to reopen
      const double reopening = targets > 0 ? stalls_.next_reopening(view.time) : -1.0;
      const bool teammates = std::any_of(robots_.begin(), robots_.end(), [](const RobotState& q) { return !q.stranded; });
      if (reopening >= 0.0 || teammates) {
        s.planned_at = view.time;
        s.waiting_until = view.time + config_.planner.replanning_period;
        if (reopening >= 0.0) s.waiting_until = std::min(s.waiting_until, reopening);
        s.waiting_for_reopening = reopening >= 0.0;
        s.stall.reset();
        events.push_back(make_event(view.step, r, "WAITING",
                                    {{"until_s", s.waiting_until},
                                     {"reason", teammates ? "no frontier it can reach; teammates exploring"
                                                          : "no frontier it can reach; a passage closed after stalls reopens"}}));
        return Escape::kWaiting;
      }
      comms.send({r, -1, "END", {}, view.step});
      stuck_reason_ = targets > 0 ? starts_.shut_in_reason(stalls_, view, mask_) : std::string();
      events.push_back(make_event(view.step, r, "END",
                                  {{"reason", stuck_reason_.empty() ? "no reachable frontier" : stuck_reason_},
                                   {"passages_closed", stalls_.closed_for_good()},
                                   {"passages_reopened", stalls_.reopened()}}));
      finished_ = true;
      return Escape::kTeamEnds;
    }
    s.stranded = false;
    s.path = cost_map_.path_to(goal);
    s.goal_cell = goal;
    s.planned_at = view.time;
    const Eigen::Vector2d gp = g.cell_center(goal);
    nlohmann::json path = nlohmann::json::array();
    for (std::size_t i = 0; i < s.path.size(); i += 5) {
      const Eigen::Vector2d c = g.cell_center(s.path[i]);
      path.push_back({c.x(), c.y()});
    }
    path.push_back({gp.x(), gp.y()});
    events.push_back(make_event(view.step, r, "PLAN",
                      {{"goal", {gp.x(), gp.y()}},
                       {"score", cost_map_.cost(goal)},
                       {"terms", {{"cost", cost_map_.cost(goal)}, {"target", to_precise ? "precise" : "frontier"}}},
                       {"path_cells", s.path.size()},
                       {"path", std::move(path)}}));
    return Escape::kPlanned;
  }

  TrialConfig config_;
  StalledPassages stalls_;
  StartReachability starts_;  // whether a passage closed for good shuts a robot in
  std::string stuck_reason_;  // set at the END where a robot was shut in
  bool finished_ = false;
  int resumed_at_step_ = -1;  // END messages sent up to this step are void (resume())
  std::vector<RobotState> robots_;
  std::vector<int> frontier_cells_;
  std::vector<FrontierCluster> clusters_;
  bool clusters_valid_ = false;
  FrontierBlacklist blacklist_;  // around escape goals reached, or stalled on
  std::vector<std::uint8_t> mask_;
  CostMap cost_map_;
  BehaviourField field_;
  std::vector<int> obstacles_, sources_;
  std::vector<Eigen::Vector2d> points_;
};

}  // namespace

PlannerRegistration reactive_registration() {
  return {"reactive",
          "behaviour-based: Gaussian potentials toward frontiers, a planned escape from local minima; reference 2.3",
          [](const TrialConfig& config) { return std::make_unique<ReactivePlanner>(config); },
          {},
          "reactive",
          std::make_shared<SettingsOf<ReactiveConfig>>()};
}

}  // namespace explora

#include "explora/deliberative_planner.h"

#include "explora/clearance.h"
#include "planners/planning_radii.h"
#include "planners/start_reachability.h"
#include "planners/visible_utility.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

namespace explora {

DeliberativePlanner::DeliberativePlanner(const TrialConfig& config)
    : config_(config),
      robots_(static_cast<std::size_t>(config.robots)),
      stalls_(config.robot.passage_radius(), config.planner.no_progress_backoff, config.planner.no_progress_tries),
      starts_(std::make_unique<StartReachability>(config.robot.passage_radius(), planning_clearance(config),
                                                  config.planner.path_cost)) {
  cost_map_.set_clearance(planning_clearance(config));
}

DeliberativePlanner::~DeliberativePlanner() = default;

VisibleRegion& DeliberativePlanner::visible_region(const PlanContext& ctx) {
  return *visible_regions_.at(static_cast<std::size_t>(ctx.thread));
}

const std::vector<std::uint8_t>& DeliberativePlanner::representative_mask(const std::vector<FrontierCluster>& clusters,
                                                                          int cells) {
  const bool step_clusters = &clusters == step_clusters_;
  if (step_clusters && mask_of_step_clusters_ && mask_.size() == static_cast<std::size_t>(cells)) return mask_;
  mask_.assign(static_cast<std::size_t>(cells), 0);
  for (const auto& c : clusters) mask_[c.representative] = 1;
  mask_of_step_clusters_ = step_clusters;
  return mask_;
}

bool DeliberativePlanner::needs_replan(int robot, const TeamView& view) const {
  const RobotPlan& p = robots_[robot];
  if (!p.has_plan) return true;
  if (view.time - p.planned_at >= config_.planner.replanning_period - 1e-9) return true;
  if (view.last_control && (*view.last_control)[robot].goal_reached) return true;
  // a path through a cell that is now occupied is obstructed
  for (int cell : p.path)
    if (view.grid->state(cell) == CellState::kOccupied) return true;
  return false;
}

void DeliberativePlanner::plan(const TeamView& view, Comms& comms, std::vector<RobotDirective>& directives,
                               std::vector<Event>& events) {
  const int n = static_cast<int>(robots_.size());
  step_clusters_ = nullptr;  // the last step's clusters are gone
  mask_of_step_clusters_ = false;
  for (int r = 0; r < n && !finished_; ++r)
    for (const Message& m : comms.inbox(r)) {
      if (m.type == "END") finished_ = finished_ || m.sent_step > resumed_at_step_;
      else receive(r, m, view);
    }
  if (finished_) {
    for (auto& d : directives) d = RobotDirective{};
    return;
  }
  starts_->remember_starts(view);

  // a goal that was reached but is still a frontier would be chosen forever: blacklist it
  const GridGeometry& geo = view.grid->geometry();
  const double blacklist_radius = goal_blacklist_radius_cells(config_);
  for (int r = 0; r < n; ++r)
    if (view.last_control && (*view.last_control)[r].goal_reached && robots_[r].goal_cell >= 0)
      blacklist_.add(geo, robots_[r].goal_cell, blacklist_radius);
  // a robot that stays in one place while it has a goal gives that goal up, for a while
  const PlannerConfig& pc = config_.planner;
  for (int r = 0; r < n; ++r) {
    RobotPlan& p = robots_[r];
    const Eigen::Vector2d here = view.estimate->poses[r].position();
    if (!p.has_plan || (here - p.progress_anchor).norm() >= pc.no_progress_distance) {
      p.progress_anchor = here;
      p.progress_since = view.time;
    } else if (pc.no_progress_time > 0.0 && view.time - p.progress_since >= pc.no_progress_time && p.goal_cell >= 0) {
      give_up(r, p.goal_cell, view, events);
      p.has_plan = false;
      p.progress_anchor = here;
      p.progress_since = view.time;
    }
  }

  if (pc.close_stalled_passages && pc.seen_blocked_distance > 0.0 && view.control_grid != nullptr &&
      view.control_grid != view.grid)
    for (int r = 0; r < n; ++r)
      if (robots_[r].has_plan && close_if_seen_blocked(r, view, events)) robots_[r].has_plan = false;

  closed_ = stalls_.closed(geo, view.time);
  cost_map_.set_closed(closed_);

  std::vector<int> replanning;
  for (int r = 0; r < n; ++r)
    if (view.time >= robots_[r].waiting_until && needs_replan(r, view)) replanning.push_back(r);
  before_planning(view, comms, replanning, events);
  std::sort(replanning.begin(), replanning.end());
  replanning.erase(std::unique(replanning.begin(), replanning.end()), replanning.end());
  if (replanning.empty()) return;

  // clusters once per step, shared by every robot that replans; the cost map's cells derived from
  // the grid (what the first search would begin with) meanwhile
  std::vector<int> frontier;
  view.run_parallel(2, [&](int item, int) {
    if (item == 0) frontier = find_frontier_cells(*view.grid);
    else cost_map_.prepare(*view.grid, config_.planner.path_cost);
  });
  blacklist_.remove_from(frontier);
  remove_given_up(geo, view.time, frontier);
  std::vector<FrontierCluster> clusters = cluster_frontiers(*view.grid, frontier, config_.planner.cluster_min_size);
  // within the blacklist's radius, so that reaching a moved goal still blacklists its cluster's middle
  move_goals_out_of_cramped(*view.grid, cost_map_.clearance(), blacklist_radius, clusters);

  step_clusters_ = &clusters;
  mask_of_step_clusters_ = false;
  auto robot_cell = [&](int r) { return geo.clamped_index_at(view.estimate->poses[r].x, view.estimate->poses[r].y); };
  // robots that choose independently choose at once (the goals and paths of a sequential loop)
  const int count = static_cast<int>(replanning.size());
  std::vector<std::optional<Choice>> chosen;
  std::vector<std::vector<int>> chosen_paths;
  const bool at_once = chooses_independently() && view.parallel != nullptr && view.threads > 1 && count > 1;
  while (static_cast<int>(visible_regions_.size()) < std::max(1, at_once ? view.threads : 1))
    visible_regions_.push_back(std::make_unique<VisibleRegion>());
  if (at_once) {
    while (static_cast<int>(thread_cost_maps_.size()) < view.threads - 1) {
      auto map = std::make_unique<CostMap>();
      map->set_clearance(cost_map_.clearance());
      map->share_derived_cells_of(&cost_map_);
      thread_cost_maps_.push_back(std::move(map));
    }
    // cost_map_ was prepared beside the frontier above: the thread maps read its derived cells
    representative_mask(clusters, geo.size());  // built here, read by every thread
    chosen.resize(static_cast<std::size_t>(count));
    chosen_paths.resize(static_cast<std::size_t>(count));
    view.run_parallel(count, [&](int i, int thread) {
      CostMap& map = thread == 0 ? cost_map_ : *thread_cost_maps_[static_cast<std::size_t>(thread - 1)];
      map.set_closed(closed_);
      const int r = replanning[static_cast<std::size_t>(i)];
      std::vector<Event> none;  // chooses_independently(): no events
      PlanContext ctx{view, r, robot_cell(r), clusters, map, comms, none, thread};
      chosen[static_cast<std::size_t>(i)] = choose_goal(ctx);
      if (chosen[static_cast<std::size_t>(i)]) chosen_paths[static_cast<std::size_t>(i)] = map.path_to(chosen[static_cast<std::size_t>(i)]->goal_cell);
    });
  }
  std::vector<int> stranded;  // robots that found no target and no retry to wait for
  for (int i = 0; i < count; ++i) {
    const int r = replanning[static_cast<std::size_t>(i)];
    std::optional<Choice> choice;
    std::vector<int> path_cells;
    if (at_once) {
      choice = std::move(chosen[static_cast<std::size_t>(i)]);
      path_cells = std::move(chosen_paths[static_cast<std::size_t>(i)]);
    } else {
      PlanContext ctx{view, r, robot_cell(r), clusters, cost_map_, comms, events};
      choice = choose_goal(ctx);
      if (choice) path_cells = cost_map_.path_to(choice->goal_cell);
    }
    RobotPlan& p = robots_[r];
    p.waiting_until = -1.0;
    p.waiting_for_retry = false;
    if (!choice) {
      // shut in by a passage closed for good on its way back: it reopens after a back-off (waited for below)
      if (!clusters.empty()) starts_->reopen_what_shuts_in(stalls_, view, r, events);
      // a closed passage is worth waiting for only while some frontier is left (behind it, maybe)
      if (const double retry = next_retry(view.time, !clusters.empty()); retry >= 0.0) {
        // only goals given up are left (or none reachable now): wait for the next retry, or at
        // most a replanning period, for what the others may reveal meanwhile
        p.has_plan = false;
        p.waiting_until = std::min(retry, view.time + config_.planner.replanning_period);
        p.waiting_for_retry = true;
        directives[r] = RobotDirective{};
        events.push_back(make_event(view.step, r, "WAITING",
                                    {{"until_s", p.waiting_until}, {"given_up", given_up_.size()}}));
        continue;
      }
      // none it can reach: decided once every robot of this step has planned (below)
      p.has_plan = false;
      directives[r] = RobotDirective{};
      stranded.push_back(r);
      continue;
    }
    p.has_plan = true;
    p.planned_at = view.time;
    p.goal_cell = choice->goal_cell;
    p.path = std::move(path_cells);
    const Eigen::Vector2d goal = geo.cell_center(choice->goal_cell);
    // the path in metres, every 5th cell and the goal, for pictures of the plan
    nlohmann::json path = nlohmann::json::array();
    for (std::size_t i = 0; i < p.path.size(); i += 5) {
      const Eigen::Vector2d c = geo.cell_center(p.path[i]);
      path.push_back({c.x(), c.y()});
    }
    path.push_back({goal.x(), goal.y()});
    RobotDirective& d = directives[r];
    d.mode = RobotDirective::Mode::kFollowPath;
    d.path = p.path;
    d.goal = goal;
    d.has_goal = true;
    d.behaviour = "frontier";
    events.push_back(make_event(view.step, r, "PLAN",
                      {{"goal", {goal.x(), goal.y()}},
                       {"score", choice->score},
                       {"terms", choice->terms},
                       {"path_cells", p.path.size()},
                       {"path", std::move(path)},
                       {"clusters", clusters.size()}}));
  }
  if (stranded.empty()) return;
  // a robot that reaches no frontier while a teammate still has a goal waits for what that one
  // reveals: the frontiers beyond a passage too tight from where it stands may be the others'
  // (the grid is the same, the places differ). When no robot has a goal the team is done.
  if (std::any_of(robots_.begin(), robots_.end(), [](const RobotPlan& q) { return q.has_plan; })) {
    for (int r : stranded) {
      robots_[r].waiting_until = view.time + config_.planner.replanning_period;
      events.push_back(make_event(view.step, r, "WAITING",
                                  {{"until_s", robots_[r].waiting_until}, {"reason", "no frontier it can reach; teammates exploring"}}));
    }
    return;
  }
  // no reachable target for any robot: the first of them ends the team's exploration (reference 2.0)
  const int r = stranded.front();
  comms.send({r, -1, "END", {}, view.step});
  stuck_reason_ = clusters.empty() ? std::string() : starts_->shut_in_reason(stalls_, view, representative_mask(clusters, geo.size()));
  events.push_back(make_event(view.step, r, "END",
                              {{"reason", stuck_reason_.empty() ? "no reachable frontier" : stuck_reason_},
                               {"passages_closed", stalls_.closed_for_good()},
                               {"passages_reopened", stalls_.reopened()}}));
  finished_ = true;
  for (auto& d : directives) d = RobotDirective{};
}

void DeliberativePlanner::give_up(int robot, int goal_cell, const TeamView& view, std::vector<Event>& events) {
  const GridGeometry& geo = view.grid->geometry();
  const PlannerConfig& pc = config_.planner;
  const double radius = goal_blacklist_radius_cells(config_);
  const Eigen::Vector2d at = geo.cell_center(goal_cell);
  if (blacklist_.contains(goal_cell)) {
    // abandoned already (by another robot that failed it in this same step): nothing to retry
    nlohmann::json data = {{"goal", {at.x(), at.y()}}, {"after_s", view.time - robots_[robot].progress_since}, {"abandoned", true}};
    record_stall(robot, view, data);
    events.push_back(make_event(view.step, robot, "NO_PROGRESS", std::move(data)));
    return;
  }
  // the same place as an earlier failure when within the blacklist's radius of it
  auto same = std::find_if(given_up_.begin(), given_up_.end(), [&](const GivenUp& g) {
    return std::hypot(geo.cell_x(g.cell) - geo.cell_x(goal_cell), geo.cell_y(g.cell) - geo.cell_y(goal_cell)) <= radius;
  });
  if (same == given_up_.end()) same = given_up_.insert(given_up_.end(), GivenUp{goal_cell, 0, 0.0});
  same->cell = goal_cell;
  ++same->tries;
  nlohmann::json data = {{"goal", {at.x(), at.y()}}, {"after_s", view.time - robots_[robot].progress_since}, {"tries", same->tries}};
  if (same->tries >= pc.no_progress_tries) {
    blacklist_.add(geo, goal_cell, radius);
    given_up_.erase(same);
    data["abandoned"] = true;
  } else {
    same->retry_at = view.time + pc.no_progress_backoff * std::pow(2.0, same->tries - 1);
    data["retry_at_s"] = same->retry_at;
  }
  record_stall(robot, view, data);
  events.push_back(make_event(view.step, robot, "NO_PROGRESS", std::move(data)));
}

bool DeliberativePlanner::close_if_seen_blocked(int robot, const TeamView& view, std::vector<Event>& events) {
  // the planner's grid votes old submaps drawn at another drift: near a door or in clutter they
  // may outvote what the laser shows now, and the path goes where the controller's grid (and the
  // world) is blocked. Closed as a stall, the place gets the stalls' back-off, tries and reopening.
  const std::vector<int>& path = robots_[robot].path;
  if (path.empty()) return false;
  const GridGeometry& geo = view.grid->geometry();
  const Eigen::Vector2d here = view.estimate->poses[robot].position();
  // nearer than this the footprint guard decides, and a disc closed there would hold the robot's
  // own cell, where a search ignores every closure
  const double near = config_.robot.passage_radius() + geo.resolution;
  const double far = config_.planner.seen_blocked_distance;
  const OccupancyGrid& control = view.local_grid();
  for (std::size_t k = nearest_path_cell(geo, path, here); k < path.size(); ++k) {
    const double d = (geo.cell_center(path[k]) - here).norm();
    if (d > far) break;
    if (d < near || control.state(path[k]) != CellState::kOccupied) continue;
    const Eigen::Vector2d at = geo.cell_center(path[k]);
    nlohmann::json data = {{"at", {at.x(), at.y()}}, {"ahead_m", d}};
    if (!stalls_.record_at(geo, path[k], view.time, data)) return false;  // closed for good already
    events.push_back(make_event(view.step, robot, "PATH_BLOCKED", std::move(data)));
    return true;
  }
  return false;
}

void DeliberativePlanner::record_stall(int robot, const TeamView& view, nlohmann::json& data) {
  if (!config_.planner.close_stalled_passages) return;
  stalls_.record(view.grid->geometry(), robots_[robot].path, view.estimate->poses[robot].position(), view.time, data);
}

void DeliberativePlanner::remove_given_up(const GridGeometry& geo, double time, std::vector<int>& cells) const {
  const double radius = goal_blacklist_radius_cells(config_);
  std::vector<std::pair<int, int>> waiting;  // cell coordinates of goals not yet due
  for (const GivenUp& g : given_up_)
    if (g.retry_at > time) waiting.emplace_back(geo.cell_x(g.cell), geo.cell_y(g.cell));
  if (waiting.empty()) return;
  const double r2 = radius * radius;
  std::erase_if(cells, [&](int c) {
    const int x = geo.cell_x(c), y = geo.cell_y(c);
    for (const auto& [gx, gy] : waiting)
      if (static_cast<double>((x - gx) * (x - gx) + (y - gy) * (y - gy)) <= r2) return true;
    return false;
  });
}

bool DeliberativePlanner::awaits_retry(double time) const {
  return !finished_ && std::any_of(robots_.begin(), robots_.end(), [time](const RobotPlan& p) {
           return p.waiting_for_retry && p.waiting_until > time;
         });
}

bool DeliberativePlanner::resume(int step) {
  if (!finished_ || !stuck_reason_.empty()) return false;
  finished_ = false;
  resumed_at_step_ = step;
  for (RobotPlan& p : robots_) {
    p.has_plan = false;
    p.waiting_until = -1.0;
    p.waiting_for_retry = false;
  }
  return true;
}

double DeliberativePlanner::next_retry(double time, bool with_stalls) const {
  double next = -1.0;
  for (const GivenUp& g : given_up_)
    if (g.retry_at > time && (next < 0.0 || g.retry_at < next)) next = g.retry_at;
  if (with_stalls) {
    const double reopening = stalls_.next_reopening(time);
    if (reopening >= 0.0 && (next < 0.0 || reopening < next)) next = reopening;
  }
  return next;
}

}  // namespace explora

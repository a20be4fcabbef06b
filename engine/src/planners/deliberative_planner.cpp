#include "explora/deliberative_planner.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

namespace explora {

DeliberativePlanner::DeliberativePlanner(const TrialConfig& config)
    : config_(config), robots_(static_cast<std::size_t>(config.robots)) {}

const std::vector<std::uint8_t>& DeliberativePlanner::representative_mask(const std::vector<FrontierCluster>& clusters,
                                                                          int cells) {
  mask_.assign(static_cast<std::size_t>(cells), 0);
  for (const auto& c : clusters) mask_[c.representative] = 1;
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
  for (int r = 0; r < n && !finished_; ++r)
    for (const Message& m : comms.inbox(r)) {
      if (m.type == "END") finished_ = true;
      else receive(r, m, view);
    }
  if (finished_) {
    for (auto& d : directives) d = RobotDirective{};
    return;
  }

  // a goal that was reached but is still a frontier would be chosen forever: blacklist it
  const GridGeometry& geo = view.grid->geometry();
  const double blacklist_radius = config_.controller.goal_tolerance_cells + 1.0;
  for (int r = 0; r < n; ++r)
    if (view.last_control && (*view.last_control)[r].goal_reached && robots_[r].goal_cell >= 0)
      blacklist_.add(geo, robots_[r].goal_cell, blacklist_radius);
  // a robot that stays in one place while it has a goal gives that goal up for good
  const PlannerConfig& pc = config_.planner;
  for (int r = 0; r < n; ++r) {
    RobotPlan& p = robots_[r];
    const Eigen::Vector2d here = view.estimate->poses[r].position();
    if (!p.has_plan || (here - p.progress_anchor).norm() >= pc.no_progress_distance) {
      p.progress_anchor = here;
      p.progress_since = view.time;
    } else if (pc.no_progress_time > 0.0 && view.time - p.progress_since >= pc.no_progress_time && p.goal_cell >= 0) {
      const Eigen::Vector2d g = geo.cell_center(p.goal_cell);
      events.push_back(make_event(view.step, r, "NO_PROGRESS", {{"goal", {g.x(), g.y()}}, {"after_s", view.time - p.progress_since}}));
      blacklist_.add(geo, p.goal_cell, blacklist_radius);
      p.has_plan = false;
      p.progress_anchor = here;
      p.progress_since = view.time;
    }
  }

  std::vector<int> replanning;
  for (int r = 0; r < n; ++r)
    if (needs_replan(r, view)) replanning.push_back(r);
  before_planning(view, comms, replanning, events);
  std::sort(replanning.begin(), replanning.end());
  replanning.erase(std::unique(replanning.begin(), replanning.end()), replanning.end());
  if (replanning.empty()) return;

  // clusters once per step, shared by every robot that replans
  std::vector<int> frontier = find_frontier_cells(*view.grid);
  blacklist_.remove_from(frontier);
  const std::vector<FrontierCluster> clusters = cluster_frontiers(*view.grid, frontier, config_.planner.cluster_min_size);

  for (int r : replanning) {
    const Pose2& pose = view.estimate->poses[r];
    int cell = geo.index_at(pose.x, pose.y);
    if (cell < 0) cell = geo.index(std::clamp(geo.world_to_cell_x(pose.x), 0, geo.width - 1),
                                   std::clamp(geo.world_to_cell_y(pose.y), 0, geo.height - 1));
    PlanContext ctx{view, r, cell, clusters, cost_map_, comms, events};
    const std::optional<Choice> choice = choose_goal(ctx);
    RobotPlan& p = robots_[r];
    if (!choice) {
      // no reachable target: this robot ends the team's exploration (reference 2.0)
      comms.send({r, -1, "END", {}, view.step});
      events.push_back(make_event(view.step, r, "END", {{"reason", "no reachable frontier"}}));
      finished_ = true;
      for (auto& d : directives) d = RobotDirective{};
      return;
    }
    p.has_plan = true;
    p.planned_at = view.time;
    p.goal_cell = choice->goal_cell;
    p.path = cost_map_.path_to(choice->goal_cell);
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
}

}  // namespace explora

#include "planners/start_reachability.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "explora/slam.h"

namespace explora {

StartReachability::StartReachability(double radius, double clearance, const PathCostConfig& path_cost)
    : radius_(radius), path_cost_(path_cost) {
  map_.set_clearance(clearance);
}

void StartReachability::remember_starts(const TeamView& view) {
  if (!starts_.empty()) return;
  for (const Pose2& p : view.estimate->poses) starts_.push_back(p.position());
}

bool StartReachability::cuts_off(const TeamView& view, int robot, const std::vector<std::uint8_t>& closed) {
  if (robot < 0 || robot >= static_cast<int>(starts_.size())) return false;
  return !reaches_start(view, robot, &closed) && reaches_start(view, robot, nullptr);
}

bool StartReachability::reopen_what_shuts_in(StalledPassages& stalls, const TeamView& view, int robot,
                                             std::vector<Event>& events) {
  if (stalls.closed_for_good() == 0 || robot < 0 || robot >= static_cast<int>(starts_.size())) return false;
  asked_.resize(starts_.size());
  const GridGeometry& g = view.grid->geometry();
  const Pose2& pose = view.estimate->poses[static_cast<std::size_t>(robot)];
  const int cell = g.clamped_index_at(pose.x, pose.y);
  Asked& last = asked_[static_cast<std::size_t>(robot)];
  if (last.cell == cell && last.generation == stalls.generation()) return false;
  nlohmann::json reopened = nlohmann::json::array();
  const int n = stalls.reopen_cutting_off(
      g, view.time, [&](const std::vector<std::uint8_t>& closed) { return cuts_off(view, robot, closed); }, reopened);
  last = {cell, stalls.generation()};
  if (n == 0) return false;
  events.push_back(make_event(view.step, robot, "PASSAGES_REOPENED",
                              {{"places", std::move(reopened)}, {"reason", "closed for good, they cut the robot off from its start"}}));
  return true;
}

std::string StartReachability::shut_in_reason(const StalledPassages& stalls, const TeamView& view,
                                              const std::vector<std::uint8_t>& frontier) {
  if (stalls.closed_for_good() == 0 || frontier.empty()) return {};
  const std::vector<std::uint8_t> closed = stalls.closed_for_good_cells(view.grid->geometry());
  for (int r = 0; r < static_cast<int>(starts_.size()); ++r)
    if (cuts_off(view, r, closed) && reaches(view, r, frontier, nullptr))
      return "robot " + std::to_string(r) + " is shut in: the " + std::to_string(stalls.closed_for_good()) +
             " passages closed for good after stalls leave it no path back to its start, nor to the frontier it reaches without them";
  return {};
}

bool StartReachability::reaches_start(const TeamView& view, int robot, const std::vector<std::uint8_t>* closed) {
  const OccupancyGrid& grid = *view.grid;
  const GridGeometry& g = grid.geometry();
  const Eigen::Vector2d start = starts_[static_cast<std::size_t>(robot)];
  targets_.assign(static_cast<std::size_t>(g.size()), 0);
  const int reach = static_cast<int>(std::ceil(radius_ / g.resolution));
  const int start_cell = g.clamped_index_at(start.x(), start.y());
  const int sx = g.cell_x(start_cell), sy = g.cell_y(start_cell);
  bool marked = false;
  for (int y = std::max(0, sy - reach); y <= std::min(g.height - 1, sy + reach); ++y)
    for (int x = std::max(0, sx - reach); x <= std::min(g.width - 1, sx + reach); ++x) {
      const int c = g.index(x, y);
      if ((g.cell_center(c) - start).norm() > radius_ + 1e-9 || grid.state(c) == CellState::kOccupied) continue;
      targets_[static_cast<std::size_t>(c)] = 1;
      marked = true;
    }
  return marked && reaches(view, robot, targets_, closed);
}

bool StartReachability::reaches(const TeamView& view, int robot, const std::vector<std::uint8_t>& targets,
                                const std::vector<std::uint8_t>* closed) {
  const GridGeometry& g = view.grid->geometry();
  const Pose2& pose = view.estimate->poses[static_cast<std::size_t>(robot)];
  const int from = g.clamped_index_at(pose.x, pose.y);
  map_.set_closed(closed);
  map_.compute(*view.grid, from, path_cost_, targets, 1);
  map_.set_closed(nullptr);
  return !map_.settled_targets().empty();
}

}  // namespace explora

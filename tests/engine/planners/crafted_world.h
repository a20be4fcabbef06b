// A hand-made map for strategy tests, driven through the planner directly (no simulator): a
// corridor 2 m wide from x = 2 to x = 26 m at y 5..7 m, closed by walls, that opens at its left end
// onto a small walled pocket of unknown space (frontier A, about 460 unknown cells behind it) and at
// its right end onto a wide unknown area (frontier B). Optionally a 2 m gap in the upper wall at
// x = 14..16 m opens onto the unknown space above (frontier C). Everything else is unknown.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "explora/config.h"
#include "explora/occupancy_grid.h"
#include "explora/planner.h"
#include "explora/trial.h"

namespace explora::testing {

// known free inside [0, w) x [0, h) m with a wall ring; cells with x >= unknown_x unknown
inline OccupancyGrid walled_grid(double w, double h, double unknown_x) {
  GridGeometry g;
  g.resolution = 0.1;
  g.width = static_cast<int>(std::lround(w / 0.1));
  g.height = static_cast<int>(std::lround(h / 0.1));
  OccupancyGrid grid(g, GridConfig{});
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const bool ring = x == 0 || y == 0 || x == g.width - 1 || y == g.height - 1;
      grid.set_state(g.index(x, y), g.cell_center(x, y).x() >= unknown_x ? CellState::kUnknown
                                    : ring                                ? CellState::kOccupied
                                                                          : CellState::kFree);
    }
  return grid;
}

inline void wall(OccupancyGrid& grid, double x0, double y0, double x1, double y1) {
  const GridGeometry& g = grid.geometry();
  // a wall up to the grid's edge ends in its last row (y1 = 4.0 m is row 40 of 40 rows)
  for (int y = g.world_to_cell_y(y0); y <= std::min(g.world_to_cell_y(y1), g.height - 1); ++y)
    for (int x = g.world_to_cell_x(x0); x <= std::min(g.world_to_cell_x(x1), g.width - 1); ++x)
      grid.set_state(g.index(x, y), CellState::kOccupied);
}

inline GridGeometry crafted_geometry() { return GridGeometry{0.0, 0.0, 0.1, 300, 120}; }

inline OccupancyGrid crafted_corridor(bool side_gap) {
  OccupancyGrid grid(crafted_geometry(), GridConfig{});
  const GridGeometry& g = grid.geometry();
  const auto set = [&](int x, int y, CellState s) { grid.set_state(g.index(x, y), s); };
  for (int x = 20; x <= 260; ++x)
    for (int y = 50; y <= 70; ++y) set(x, y, CellState::kFree);
  for (int x = 20; x <= 260; ++x) {
    set(x, 49, CellState::kOccupied);
    if (!side_gap || x < 140 || x > 160) set(x, 71, CellState::kOccupied);
  }
  // the pocket behind frontier A: unknown cells x 5..19, y 45..75, walled all round
  for (int y = 44; y <= 76; ++y) set(4, y, CellState::kOccupied);
  for (int x = 4; x <= 20; ++x) {
    set(x, 44, CellState::kOccupied);
    set(x, 76, CellState::kOccupied);
  }
  for (int y = 44; y <= 49; ++y) set(20, y, CellState::kOccupied);
  for (int y = 71; y <= 76; ++y) set(20, y, CellState::kOccupied);
  return grid;
}

// the crafted corridor and a closed, fully known room of 3 x 3 m below it (x 10..13 m, y 0.5..3.5 m)
inline OccupancyGrid corridor_and_closed_room() {
  OccupancyGrid grid = crafted_corridor(false);
  const GridGeometry& g = grid.geometry();
  for (int x = 100; x <= 130; ++x)
    for (int y = 5; y <= 35; ++y)
      grid.set_state(g.index(x, y), x == 100 || x == 130 || y == 5 || y == 35 ? CellState::kOccupied : CellState::kFree);
  return grid;
}

/// A planner driven step by step on a fixed map with robots that do not move.
struct CraftedTeam {
  CraftedTeam(TrialConfig c, OccupancyGrid g, std::vector<Pose2> p)
      : config(std::move(c)),
        grid(std::move(g)),
        poses(std::move(p)),
        comms(config.comms, static_cast<int>(poses.size()), Rng(7)),
        directives(poses.size()),
        control(poses.size()) {
    config.robots = static_cast<int>(poses.size());
    estimate.poses = poses;
    estimate.pose_covariances.assign(poses.size(), Eigen::Matrix3d::Zero());
    planner = make_planner(config);
  }

  /// One step: deliver last step's messages, plan, keep the events; returns this step's events.
  std::vector<Event> step() {
    comms.deliver(poses);
    TeamView view;
    view.step = step_number;
    view.time = step_number * config.simulation.dt;
    view.config = &config;
    view.grid = &grid;
    view.control_grid = control_grid ? &*control_grid : nullptr;
    view.estimate = &estimate;
    view.last_control = &control;
    std::vector<Event> now;
    planner->plan(view, comms, directives, now);
    for (const Message& m : comms.take_sent()) sent.push_back(m);
    events.insert(events.end(), now.begin(), now.end());
    ++step_number;
    return now;
  }

  TrialConfig config;
  OccupancyGrid grid;
  std::optional<OccupancyGrid> control_grid;  // the controller's own grid (TeamView::control_grid), where set
  std::vector<Pose2> poses;
  TeamEstimate estimate;
  Comms comms;
  std::unique_ptr<Planner> planner;
  std::vector<RobotDirective> directives;
  std::vector<ControlOutput> control;
  std::vector<Event> events;
  std::vector<Message> sent;
  int step_number = 0;
};

/// Steps `team` until its planner says it is finished, at most `limit` steps: the step index at
/// which it did, or -1 when it did not.
inline int steps_to_finish(CraftedTeam& team, int limit) {
  for (int k = 0; k < limit; ++k) {
    team.step();
    if (team.planner->finished()) return k;
  }
  return -1;
}

/// Runs `planner` on the bundled `small` scenario and expects it to end by itself (END) inside the
/// step cap with at least 90 % of the reachable free space known.
inline void expect_explores_small(const std::string& planner, int robots, const std::string& slam) {
  TrialConfig c;
  c.planner.name = planner;
  c.robots = robots;
  c.slam.backend = slam;
  const Scenario scenario = load_scenario("small");
  apply_scenario_defaults(c, scenario);
  const TrialResult r = run_trial(scenario, c);
  EXPECT_EQ(r.status, "finished") << planner << " " << robots << " " << slam << ": " << r.reason;
  EXPECT_EQ(r.termination, "done") << planner << " " << robots << " " << slam << ": " << r.reason;
  EXPECT_GE(r.metrics.explored_fraction, 0.9) << planner << " " << robots << " " << slam;
}

}  // namespace explora::testing

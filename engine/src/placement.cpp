// Start poses of a team: the scenario's fixed starts, or the grouped random placement of
// reference 1.1 (robot 0 somewhere open, the others within its sight, headings facing landmarks).
#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

#include "explora/error.h"
#include "explora/robot.h"
#include "explora/scenario.h"
#include "explora/stereo_camera.h"
#include "explora/world.h"

namespace explora {
namespace {

constexpr int kAttempts = 10000;        // position draws in all before placement gives up
constexpr int kHeadingDraws = 200;      // heading draws per robot; the best one is kept after that
constexpr int kOtherDraws = 500;        // draws per follower before robot 0 is drawn again
constexpr int kWeakSpots = 20;          // spots seeing too few landmarks before the best is kept

// The cells robots may start in: the largest 8-connected component of the cells where the
// robot's centre keeps its passage radius from every wall (World::passable). A room whose door
// the footprint does not pass is a component of its own, so no team starts sealed in it (the
// whole Willow Garage floor, 5 robots, seed 1, started in one and ended `done` after 53 s with
// 1.9 % explored while the placement still joined components through any free cell).
std::vector<int> start_cells(const World& world, double passage_radius) {
  const GridGeometry& g = world.geometry();
  const std::vector<std::uint8_t> passable = world.passable(passage_radius);
  std::vector<int> label(g.size(), -1);
  std::vector<int> queue;
  int best_label = -1, best_size = 0, next_label = 0;
  for (int seed = 0; seed < g.size(); ++seed) {
    if (!passable[seed] || label[seed] >= 0) continue;
    queue.assign(1, seed);
    label[seed] = next_label;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const int ix = g.cell_x(queue[head]), iy = g.cell_y(queue[head]);
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (!g.in_bounds(ix + dx, iy + dy)) continue;
          const int n = g.index(ix + dx, iy + dy);
          if (!passable[n] || label[n] >= 0) continue;
          label[n] = next_label;
          queue.push_back(n);
        }
      }
    }
    if (static_cast<int>(queue.size()) > best_size) {
      best_size = static_cast<int>(queue.size());
      best_label = next_label;
    }
    ++next_label;
  }
  std::vector<int> cells;
  for (int i = 0; i < g.size(); ++i)
    if (label[i] == best_label && best_label >= 0) cells.push_back(i);
  return cells;
}

// Start cells within max_distance of p that p sees in a straight line.
std::vector<int> visible_cells(const World& world, const std::vector<std::uint8_t>& allowed, const Eigen::Vector2d& p,
                               double max_distance) {
  const GridGeometry& g = world.geometry();
  const int x0 = std::max(0, g.world_to_cell_x(p.x() - max_distance));
  const int x1 = std::min(g.width - 1, g.world_to_cell_x(p.x() + max_distance));
  const int y0 = std::max(0, g.world_to_cell_y(p.y() - max_distance));
  const int y1 = std::min(g.height - 1, g.world_to_cell_y(p.y() + max_distance));
  std::vector<int> out;
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      const int i = g.index(ix, iy);
      if (!allowed[i]) continue;
      const Eigen::Vector2d c = g.cell_center(i);
      if ((c - p).squaredNorm() > max_distance * max_distance) continue;
      if (world.line_of_sight(p, c, 0.0)) out.push_back(i);
    }
  }
  return out;
}

// Draws headings until the camera sees enough landmarks, keeping the best one; returns how many
// landmarks it sees, or -1 when every heading collides.
int choose_heading(const World& world, const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& footprint,
                   const CameraConfig& camera, int min_seen, Rng& rng, Pose2& pose) {
  int best_seen = -1;
  for (int k = 0; k < kHeadingDraws; ++k) {
    const Pose2 candidate{p.x(), p.y(), rng.uniform(-kPi, kPi)};
    if (world.footprint_collides(candidate, footprint)) continue;
    const int seen = count_visible_landmarks(world, candidate, camera);
    if (seen > best_seen) {
      best_seen = seen;
      pose = candidate;
    }
    if (seen >= min_seen) break;
  }
  return best_seen;
}

}  // namespace

std::vector<Pose2> choose_start_poses(const Scenario& scenario, const World& world, int robots,
                                      const RobotConfig& robot, const CameraConfig& camera, Rng& rng) {
  assert(robots >= 1);
  const SourceLocation where{scenario.source_path, 0, 0};
  if (!scenario.placement) {
    if (static_cast<int>(scenario.starts.size()) < robots) {
      throw InputError(where, "scenario '" + scenario.name + "' has " + std::to_string(scenario.starts.size()) +
                                  " start poses but the trial asks for " + std::to_string(robots) + " robots");
    }
    return {scenario.starts.begin(), scenario.starts.begin() + robots};
  }

  const GroupedPlacement& gp = *scenario.placement;
  const std::vector<Eigen::Vector2d> footprint = robot.footprint_points();
  const GridGeometry& g = world.geometry();
  const std::vector<int> cells = start_cells(world, robot.passage_radius());
  std::vector<std::uint8_t> allowed(g.size(), 0);
  for (const int i : cells) allowed[i] = 1;

  // a spot whose best heading sees too few landmarks is redrawn a few times, then the best such
  // spot is kept, so scenarios with few landmarks still get a start
  int attempts = 0;
  while (!cells.empty() && attempts < kAttempts) {
    // robot 0: open space around it, enough free cells in sight
    std::vector<Pose2> poses(1);
    std::vector<int> seen;
    int best0 = -1, weak0 = 0;
    while (attempts < kAttempts) {
      ++attempts;
      const Eigen::Vector2d p0 = g.cell_center(cells[rng.uniform_index(cells.size())]);
      if (world.clearance(p0) < gp.clearance) continue;
      std::vector<int> cells_seen = visible_cells(world, allowed, p0, gp.max_distance);
      if (static_cast<int>(cells_seen.size()) < gp.min_visible_cells) continue;
      Pose2 pose;
      const int n = choose_heading(world, p0, footprint, camera, gp.min_landmarks_seen, rng, pose);
      if (n < 0) continue;
      if (n > best0) {
        best0 = n;
        poses[0] = pose;
        seen = std::move(cells_seen);
      }
      if (n >= gp.min_landmarks_seen || ++weak0 >= kWeakSpots) break;
    }
    if (best0 < 0) break;

    // the others: in robot 0's sight, apart from every robot placed so far
    bool ok = true;
    for (int r = 1; r < robots && ok; ++r) {
      int best = -1, weak = 0;
      Pose2 chosen;
      for (int k = 0; k < kOtherDraws && attempts < kAttempts; ++k, ++attempts) {
        const Eigen::Vector2d p = g.cell_center(seen[rng.uniform_index(seen.size())]);
        bool apart = true;
        for (const Pose2& q : poses) apart = apart && (p - q.position()).norm() >= gp.min_separation;
        if (!apart || world.clearance(p) < gp.clearance) continue;
        Pose2 pose;
        const int n = choose_heading(world, p, footprint, camera, gp.min_landmarks_seen, rng, pose);
        if (n < 0) continue;
        if (n > best) {
          best = n;
          chosen = pose;
        }
        if (n >= gp.min_landmarks_seen || ++weak >= kWeakSpots) break;
      }
      ok = best >= 0;
      if (ok) poses.push_back(chosen);
    }
    if (ok) return poses;
  }
  throw InputError(where, "scenario '" + scenario.name + "': placement failed: no grouped start for " +
                              std::to_string(robots) + " robots (passage radius " + Validator::str(robot.passage_radius()) +
                              " m, " + std::to_string(cells.size()) + " cells it can reach, clearance " + Validator::str(gp.clearance) +
                              " m, separation " + Validator::str(gp.min_separation) + " m, " +
                              std::to_string(gp.min_visible_cells) + " visible cells) after " +
                              std::to_string(kAttempts) + " attempts");
}

}  // namespace explora

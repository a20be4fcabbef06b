#include "explora/seen_coverage.h"

#include <algorithm>
#include <optional>

#include "explora/error.h"
#include "explora/laser.h"
#include "explora/metrics.h"
#include "explora/occupancy_grid.h"
#include "explora/rng.h"
#include "explora/store.h"
#include "explora/world.h"

namespace explora {

SeenCoverage seen_coverage(const Scenario& scenario, const TrialConfig& config, const std::vector<Pose2>& start_poses,
                           const std::vector<std::vector<Pose2>>& poses) {
  const World world(scenario, config.grid.resolution, config.grid.margin);
  const std::vector<std::uint8_t> reachable = world.footprint_reachable(start_poses, config.robot.passage_radius());
  OccupancyGrid grid(world.geometry(), config.grid);
  LaserConfig laser = config.laser;
  laser.sigma = 0.0;  // the scan as the world is: what was seen, not how well it was measured
  Rng unused(0);
  LaserScan scan;
  SeenCoverage out;
  auto scan_at = [&](const Pose2& pose) {
    simulate_laser(world, pose, laser, unused, scan);
    grid.integrate(scan, laser);
    ++out.poses;
  };
  for (const Pose2& p : start_poses) scan_at(p);
  for (const std::vector<Pose2>& path : poses)
    for (const Pose2& p : path) scan_at(p);
  for (const std::uint8_t r : reachable) out.reachable_cells += r;
  out.seen_fraction = explored_fraction(reachable, grid);
  return out;
}

RecordedTruePoses read_true_poses(const Store& store, const std::string& trial_id) {
  const SourceLocation where{store.path(), 0, 0};
  const std::optional<StoredTrial> trial = store.trial(trial_id);
  if (!trial) throw InputError(where, "trial", trial_id, "no such trial in the database");
  const std::optional<std::string> content = store.scenario_content(trial_id);
  if (!content) throw InputError(where, "trial", trial_id, "has no stored scenario text");
  RecordedTruePoses out{parse_scenario(*content, store.path() + ": trial " + trial_id + " scenario"), trial->config(),
                        store.start_poses(trial_id), {}};
  out.poses.resize(static_cast<std::size_t>(std::max(trial->robots, 1)));
  std::vector<StoredRobotStep> steps = store.robot_steps(trial_id);
  std::stable_sort(steps.begin(), steps.end(), [](const auto& a, const auto& b) { return a.step < b.step; });
  for (const StoredRobotStep& s : steps) {
    if (s.robot < 0) continue;
    if (s.robot >= static_cast<int>(out.poses.size())) out.poses.resize(static_cast<std::size_t>(s.robot) + 1);
    out.poses[static_cast<std::size_t>(s.robot)].push_back(s.record.true_pose);
  }
  return out;
}

SeenCoverage seen_coverage(const Store& store, const std::string& trial_id) {
  const RecordedTruePoses r = read_true_poses(store, trial_id);
  return seen_coverage(r.scenario, r.config, r.start_poses, r.poses);
}

}  // namespace explora

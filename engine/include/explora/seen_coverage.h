// What the robots' lasers saw of the reachable space, judged from their true poses alone. The
// explored fraction a trial records compares the world with the team's own grid, drawn at the
// estimated poses, so a map that drifted loses cells that were seen (a corridor drawn 0.5 m to
// one side leaves a strip of the true one unknown behind a drawn wall). Scans from the recorded
// true poses, drawn at those poses, tell the two apart: exploration cut short leaves both low, a
// drifted map only the recorded one.
#pragma once

#include <string>
#include <vector>

#include "explora/config.h"
#include "explora/geometry.h"
#include "explora/scenario.h"

namespace explora {

class Store;

struct SeenCoverage {
  double seen_fraction = 0.0;  // of the reachable free cells, those the true-pose grid knows
  long reachable_cells = 0;    // the trial's reachable space (World::footprint_reachable)
  long poses = 0;              // robot poses scanned
};

/// The grid a trial's robots would have drawn at their true poses with a noiseless laser (the
/// configured beams, range and offset; the configured occupancy model), from the start poses and
/// every pose in poses (robot by robot, in time order), measured against the reachable space the
/// explored-fraction metric uses. start_poses also define that space.
SeenCoverage seen_coverage(const Scenario& scenario, const TrialConfig& config, const std::vector<Pose2>& start_poses,
                           const std::vector<std::vector<Pose2>>& poses);

/// What seen_coverage needs of a recorded trial: its scenario, configuration, start poses and
/// every recorded true pose, robot by robot in time order.
struct RecordedTruePoses {
  Scenario scenario;
  TrialConfig config;
  std::vector<Pose2> start_poses;
  std::vector<std::vector<Pose2>> poses;
};

/// Reads them back. Throws InputError naming the store and the trial when it is not there or its
/// scenario or configuration cannot be read. Parses YAML: one thread at a time (yaml-cpp's
/// scalar conversions share buffers), where seen_coverage itself may run on many.
RecordedTruePoses read_true_poses(const Store& store, const std::string& trial_id);

/// seen_coverage of a recorded trial (read_true_poses, then the measure).
SeenCoverage seen_coverage(const Store& store, const std::string& trial_id);

}  // namespace explora

#include "explora/report/dataset.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "explora/error.h"
#include "explora/laser.h"
#include "explora/report/chi_square.h"
#include "explora/store.h"

namespace explora::report {

namespace {

constexpr double kNoNumber = std::numeric_limits<double>::quiet_NaN();

// the laser range of the trial's configuration (the overlap radius); the default when the stored
// configuration is one this build cannot read (an older build's)
double laser_range(const StoredTrial& t) {
  try {
    return t.config().laser.range_max;
  } catch (const InputError&) {
    return LaserConfig{}.range_max;
  }
}

}  // namespace

double overlap_fraction(const std::vector<std::vector<std::pair<double, double>>>& paths, double radius) {
  if (paths.size() < 2 || !(radius > 0)) return kNoNumber;
  // buckets of radius x radius over the bounding box: a point within radius of a query lies in
  // the query's bucket or one of its eight neighbours
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  std::size_t steps = 0;
  for (const auto& path : paths) {
    steps = std::max(steps, path.size());
    for (const auto& [x, y] : path) {
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
    }
  }
  if (!(x1 >= x0)) return kNoNumber;
  const int nx = static_cast<int>((x1 - x0) / radius) + 1, ny = static_cast<int>((y1 - y0) / radius) + 1;
  struct Visit {
    double x, y;
    int robot;
  };
  std::vector<std::vector<Visit>> buckets(static_cast<std::size_t>(nx) * ny);
  auto bucket_of = [&](double x, double y) {
    return std::pair{std::clamp(static_cast<int>((x - x0) / radius), 0, nx - 1),
                     std::clamp(static_cast<int>((y - y0) / radius), 0, ny - 1)};
  };
  auto near_other = [&](double x, double y, int robot) {
    const auto [bx, by] = bucket_of(x, y);
    for (int iy = std::max(by - 1, 0); iy <= std::min(by + 1, ny - 1); ++iy)
      for (int ix = std::max(bx - 1, 0); ix <= std::min(bx + 1, nx - 1); ++ix)
        for (const Visit& v : buckets[static_cast<std::size_t>(iy) * nx + ix])
          if (v.robot != robot && (v.x - x) * (v.x - x) + (v.y - y) * (v.y - y) <= radius * radius) return true;
    return false;
  };
  double total = 0, shared = 0;
  for (std::size_t k = 0; k < steps; ++k) {
    // judge step k against the points of steps before k, then add step k's points
    for (std::size_t r = 0; r < paths.size(); ++r) {
      if (k == 0 || k >= paths[r].size()) continue;
      const auto [xa, ya] = paths[r][k - 1];
      const auto [xb, yb] = paths[r][k];
      const double d = std::hypot(xb - xa, yb - ya);
      if (!std::isfinite(d) || d == 0) continue;
      total += d;
      if (near_other(xb, yb, static_cast<int>(r))) shared += d;
    }
    for (std::size_t r = 0; r < paths.size(); ++r) {
      if (k >= paths[r].size()) continue;
      const auto [x, y] = paths[r][k];
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      const auto [bx, by] = bucket_of(x, y);
      buckets[static_cast<std::size_t>(by) * nx + bx].push_back({x, y, static_cast<int>(r)});
    }
  }
  return total > 0 ? shared / total : kNoNumber;
}

std::string describe_code_versions(const Dataset& data) {
  auto trials = [](int n) { return fmt::format("{} trial{}", n, n == 1 ? "" : "s"); };
  if (data.code_versions.empty()) return "";
  if (data.code_versions.size() == 1) {
    const auto& [version, count] = *data.code_versions.begin();
    return fmt::format("Recorded by explora {} ({}).", version, trials(count));
  }
  std::string builds;
  for (const auto& [version, count] : data.code_versions)
    builds += fmt::format("{}explora {} ({})", builds.empty() ? "" : ", ", version, trials(count));
  return fmt::format("Recorded by {} builds: {}. A code change between them can move results that the "
                     "tables set side by side.",
                     data.code_versions.size(), builds);
}

Dataset load_dataset(const std::vector<std::string>& databases, const LoadOptions& options) {
  Dataset data;
  std::set<std::string> seen;
  for (const std::string& path : databases) {
    data.sources.push_back(path);
    const auto store = Store::open(path, OpenMode::kReadOnly);
    for (const StoredTrial& t : store->trials()) {
      if (t.status != "finished" && t.status != "failed") {
        ++data.running_skipped;
        continue;
      }
      if (!seen.insert(t.trial_id).second) {
        ++data.duplicates_skipped;
        continue;
      }
      ++data.code_versions[t.code_version];
      TrialRow row;
      row.source = path;
      row.trial_id = t.trial_id;
      row.scenario = t.scenario_name;
      row.slam = t.slam;
      row.planner = t.planner;
      row.robots = t.robots;
      row.seed = t.seed;
      row.status = t.status;
      row.termination = t.termination;
      row.reason = t.reason;
      row.steps = t.steps;
      // the typed read-back (StoredTrial::result): a number a trial does not report is NaN
      const TrialMetrics m = t.result().metrics;
      row.exploration_time_s = m.exploration_time_s;
      row.explored_fraction = m.explored_fraction;
      row.occupancy_accuracy = m.occupancy_accuracy;
      row.path_length_m = m.path_length_total_m;
      row.collisions = m.collisions;
      row.map_error_rms_m = m.map_error_rms_m;
      row.map_error_mean_m = m.map_error_mean_m;
      row.map_error_mrxt = m.map_error_mrxt;
      row.ate_rms_m = m.ate_rms_m;
      row.landmarks_mapped = m.landmarks_mapped;
      row.nees_mean = m.nees_mean;
      row.nees_in_bounds_fraction = m.nees_in_bounds_fraction;
      row.association_precision = m.association_precision;
      row.association_recall = m.association_recall;
      row.association_true = static_cast<double>(m.association_true);
      row.association_false = static_cast<double>(m.association_false);
      row.association_missed = static_cast<double>(m.association_missed);
      row.association_duplicates = static_cast<double>(m.association_duplicates);
      row.landmarks_rejected_full = static_cast<double>(m.landmarks_rejected_full);

      const std::vector<StoredTeamStep> team = store->team_steps(t.trial_id);
      row.time_to_90_s = row.time_to_99_s = kNoNumber;
      for (const StoredTeamStep& s : team) {
        const double f = s.record.explored_fraction;
        if (std::isnan(row.time_to_90_s) && f >= kExploredThresholds[0]) row.time_to_90_s = s.record.time;
        if (std::isnan(row.time_to_99_s) && f >= kExploredThresholds[1]) row.time_to_99_s = s.record.time;
      }
      const std::size_t stride = team.size() / kCurvePoints + 1;
      for (std::size_t i = 0; i < team.size(); ++i)
        if (i % stride == 0 || i + 1 == team.size())
          row.explored_curve.emplace_back(team[i].record.time, team[i].record.explored_fraction);
      for (const StoredTeamStep& s : team)
        if (s.record.nees_dof >= kPoseDof)
          row.nees_steps.push_back({s.record.time, s.record.nees, s.record.nees_dof / kPoseDof});

      row.overlap_fraction = kNoNumber;
      if (options.overlap && t.robots > 1) {
        std::vector<std::vector<std::pair<double, double>>> paths(static_cast<std::size_t>(t.robots));
        for (const StoredRobotStep& s : store->robot_steps(t.trial_id))
          if (s.robot >= 0 && s.robot < t.robots)
            paths[static_cast<std::size_t>(s.robot)].emplace_back(s.record.true_pose.x, s.record.true_pose.y);
        row.overlap_fraction = overlap_fraction(paths, laser_range(t));
      }
      data.trials.push_back(std::move(row));
    }
  }
  return data;
}

}  // namespace explora::report

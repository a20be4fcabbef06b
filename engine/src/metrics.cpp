#include "explora/metrics.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "explora/scenario.h"
#include "explora/slam.h"

namespace explora {
namespace {

// NaN is not JSON: absent values become null
nlohmann::ordered_json number_or_null(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr; }

}  // namespace

nlohmann::ordered_json TrialResult::to_json() const {
  nlohmann::ordered_json j;
  j["status"] = status;
  j["termination"] = termination;
  j["reason"] = reason;
  j["exploration_time_s"] = metrics.exploration_time_s;
  j["steps"] = metrics.steps;
  j["explored_fraction"] = number_or_null(metrics.explored_fraction);
  j["occupancy_accuracy"] = number_or_null(metrics.occupancy_accuracy);
  j["path_length_m"] = metrics.path_length_total_m;
  j["path_length_per_robot_m"] = metrics.path_length_m;
  j["collisions"] = metrics.collisions;
  j["map_error_rms_m"] = number_or_null(metrics.map_error_rms_m);
  j["map_error_mean_m"] = number_or_null(metrics.map_error_mean_m);
  j["map_error_mrxt"] = number_or_null(metrics.map_error_mrxt);
  j["ate_rms_m"] = number_or_null(metrics.ate_rms_m);
  j["landmarks_mapped"] = metrics.landmarks_mapped;
  j["map_error_median_m"] = number_or_null(metrics.map_error_median_m);
  j["map_error_max_m"] = number_or_null(metrics.map_error_max_m);
  j["landmarks_seen"] = metrics.landmarks_seen;
  j["landmark_duplicates"] = metrics.landmark_duplicates;
  j["ate_rms_per_robot_m"] = metrics.ate_rms_per_robot_m;
  j["final_pose_error_m"] = metrics.final_pose_error_m;
  j["nees_mean"] = number_or_null(metrics.nees_mean);
  j["nees_in_bounds_fraction"] = number_or_null(metrics.nees_in_bounds_fraction);
  j["nis_mean"] = number_or_null(metrics.nis_mean);
  j["nees_mean_per_robot"] = metrics.nees_mean_per_robot;
  j["association_true"] = metrics.association_true;
  j["association_false"] = metrics.association_false;
  j["association_missed"] = metrics.association_missed;
  j["association_duplicates"] = metrics.association_duplicates;
  j["landmarks_rejected_full"] = metrics.landmarks_rejected_full;
  j["association_precision"] = number_or_null(metrics.association_precision);
  j["association_recall"] = number_or_null(metrics.association_recall);
  j["dead_reckoning_ate_rms_m"] = number_or_null(metrics.dead_reckoning_ate_rms_m);
  j["dead_reckoning_ate_rms_per_robot_m"] = metrics.dead_reckoning_ate_rms_per_robot_m;
  return j;
}

MapError landmark_map_error(const std::vector<LandmarkEstimate>& estimate, const std::vector<Landmark>& truth) {
  std::map<int, const Landmark*> by_id;
  for (const Landmark& l : truth) by_id[l.id] = &l;
  std::map<int, int> times_mapped;
  std::vector<double> errors;
  for (const LandmarkEstimate& e : estimate) {
    const auto it = by_id.find(e.true_id);
    if (it == by_id.end()) continue;
    ++times_mapped[e.true_id];
    errors.push_back((e.position - it->second->position).norm());
  }
  MapError out;
  out.mapped = static_cast<int>(errors.size());
  for (const auto& [id, n] : times_mapped) out.duplicates += n - 1;
  if (errors.empty()) return out;
  double sum = 0, sum_sq = 0;
  for (double e : errors) {
    sum += e;
    sum_sq += e * e;
  }
  const double n = static_cast<double>(errors.size());
  out.rms_m = std::sqrt(sum_sq / n);
  out.mean_m = sum / n;
  out.mrxt = std::sqrt(sum / n);
  std::sort(errors.begin(), errors.end());
  const std::size_t m = errors.size();
  out.median_m = m % 2 ? errors[m / 2] : 0.5 * (errors[m / 2 - 1] + errors[m / 2]);
  out.max_m = errors.back();
  return out;
}

double explored_fraction(const std::vector<std::uint8_t>& reachable_free, const OccupancyGrid& grid) {
  const auto& states = grid.states();
  long total = 0, known = 0;
  for (std::size_t i = 0; i < reachable_free.size(); ++i) {
    if (!reachable_free[i]) continue;
    ++total;
    known += states[i] != static_cast<std::uint8_t>(CellState::kUnknown);
  }
  return total ? static_cast<double>(known) / static_cast<double>(total) : 0.0;
}

double occupancy_accuracy(const std::vector<std::uint8_t>& truth_occupied, const OccupancyGrid& grid,
                          int tolerance_cells) {
  const GridGeometry& g = grid.geometry();
  long known = 0, correct = 0;
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix) {
      const int i = g.index(ix, iy);
      const CellState s = grid.state(i);
      if (s == CellState::kUnknown) continue;
      ++known;
      // right when a truth cell of the same class lies within the tolerance: walls are
      // rasterised whole cells thick, beam ends and grazing beams are off by up to a cell
      const std::uint8_t wanted = s == CellState::kOccupied ? 1 : 0;
      bool match = false;
      for (int dy = -tolerance_cells; dy <= tolerance_cells && !match; ++dy)
        for (int dx = -tolerance_cells; dx <= tolerance_cells && !match; ++dx)
          match = g.in_bounds(ix + dx, iy + dy) && truth_occupied[g.index(ix + dx, iy + dy)] == wanted;
      correct += match;
    }
  return known ? static_cast<double>(correct) / static_cast<double>(known) : 0.0;
}

}  // namespace explora

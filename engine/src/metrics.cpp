#include "explora/metrics.h"

#include <cmath>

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
  return j;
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

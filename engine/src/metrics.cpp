#include "explora/metrics.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "explora/scenario.h"
#include "explora/slam.h"

namespace explora {
namespace {

nlohmann::ordered_json number_or_null(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr; }

// NaN and infinities are not JSON: absent values become null
struct MetricsWriter {
  nlohmann::ordered_json& j;
  void field(const char* key, double v) { j[key] = number_or_null(v); }
  void field(const char* key, int v) { j[key] = v; }
  void field(const char* key, long v) { j[key] = v; }
  void field(const char* key, const std::vector<double>& v) { j[key] = v; }
};

struct MetricsReader {
  const nlohmann::json& j;
  const nlohmann::json* find(const char* key) const {
    const auto it = j.find(key);
    return it == j.end() ? nullptr : &*it;
  }
  // a number an older build did not write is absent (NaN), never zero; a count keeps 0
  void field(const char* key, double& v) const {
    const auto* x = find(key);
    v = !x || x->is_null() ? kNoValue : x->get<double>();
  }
  void field(const char* key, int& v) const {
    if (const auto* x = find(key); x && !x->is_null()) v = x->get<int>();
  }
  void field(const char* key, long& v) const {
    if (const auto* x = find(key); x && !x->is_null()) v = x->get<long>();
  }
  void field(const char* key, std::vector<double>& v) const {
    if (const auto* x = find(key); x && x->is_array()) {
      v.clear();
      for (const auto& e : *x) v.push_back(e.is_null() ? kNoValue : e.get<double>());
    }
  }
};

}  // namespace

nlohmann::ordered_json TrialResult::to_json() const {
  nlohmann::ordered_json j;
  j["status"] = status;
  j["termination"] = termination;
  j["reason"] = reason;
  MetricsWriter writer{j};
  metrics.visit(writer);
  return j;
}

TrialResult TrialResult::from_json(const nlohmann::json& json) {
  TrialResult r;
  if (json.contains("status")) r.status = json["status"].get<std::string>();
  if (json.contains("termination")) r.termination = json["termination"].get<std::string>();
  if (json.contains("reason")) r.reason = json["reason"].get<std::string>();
  const MetricsReader reader{json};
  r.metrics.visit(reader);
  return r;
}

void TrialMetrics::set_map_error(const MapError& error) {
  map_error_rms_m = error.rms_m;
  map_error_mean_m = error.mean_m;
  map_error_median_m = error.median_m;
  map_error_max_m = error.max_m;
  map_error_mrxt = error.mrxt;
  landmark_duplicates = error.duplicates;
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

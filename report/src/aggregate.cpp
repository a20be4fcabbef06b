#include "explora/report/aggregate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <map>

namespace explora::report {

namespace {

constexpr int kBandPoints = 60;

// a trial's explored fraction at time t: linear between recorded steps, held after the end
double explored_at(const std::vector<std::pair<double, double>>& curve, double t) {
  if (curve.empty()) return NAN;
  if (t <= curve.front().first) return curve.front().second;
  if (t >= curve.back().first) return curve.back().second;
  const auto it = std::lower_bound(curve.begin(), curve.end(), t, [](const auto& p, double v) { return p.first < v; });
  const auto& [t1, f1] = *it;
  const auto& [t0, f0] = *(it - 1);
  return t1 > t0 ? f0 + (f1 - f0) * (t - t0) / (t1 - t0) : f1;
}

ExploredBand explored_band(const Dataset& data, const std::vector<std::size_t>& rows) {
  ExploredBand band;
  double end = 0;
  for (std::size_t i : rows)
    if (!data.trials[i].explored_curve.empty()) end = std::max(end, data.trials[i].explored_curve.back().first);
  if (!(end > 0)) return band;
  std::vector<double> at;
  for (int k = 0; k <= kBandPoints; ++k) {
    const double t = end * k / kBandPoints;
    at.clear();
    for (std::size_t i : rows) {
      const double f = explored_at(data.trials[i].explored_curve, t);
      if (std::isfinite(f)) at.push_back(f);
    }
    std::sort(at.begin(), at.end());
    band.time_s.push_back(t);
    band.median.push_back(quantile_sorted(at, 0.5));
    band.q25.push_back(quantile_sorted(at, 0.25));
    band.q75.push_back(quantile_sorted(at, 0.75));
  }
  return band;
}

}  // namespace

std::string GroupKey::label() const {
  return fmt::format("{} / {} / {} / {} robot{}", scenario, slam, planner, robots, robots == 1 ? "" : "s");
}

const std::vector<MetricInfo>& metric_infos() {
  static const std::vector<MetricInfo> infos = {
      {"exploration_time_s", "exploration time", "s", false, &TrialRow::exploration_time_s, &GroupAggregate::exploration_time_s},
      {"explored_fraction", "explored fraction", "", true, &TrialRow::explored_fraction, &GroupAggregate::explored_fraction},
      {"occupancy_accuracy", "occupancy accuracy", "", true, &TrialRow::occupancy_accuracy, &GroupAggregate::occupancy_accuracy},
      {"path_length_m", "path length (team)", "m", false, &TrialRow::path_length_m, &GroupAggregate::path_length_m},
      {"collisions", "collisions", "", false, &TrialRow::collisions, &GroupAggregate::collisions},
      {"map_error_rms_m", "map error RMS", "m", false, &TrialRow::map_error_rms_m, &GroupAggregate::map_error_rms_m},
      {"map_error_mean_m", "map error mean", "m", false, &TrialRow::map_error_mean_m, &GroupAggregate::map_error_mean_m},
      {"map_error_mrxt", "map error (original tool)", "m^0.5", false, &TrialRow::map_error_mrxt, &GroupAggregate::map_error_mrxt},
      {"ate_rms_m", "ATE RMS", "m", false, &TrialRow::ate_rms_m, &GroupAggregate::ate_rms_m},
      {"time_to_90_s", "time to 90% explored", "s", false, &TrialRow::time_to_90_s, &GroupAggregate::time_to_90_s},
      {"time_to_99_s", "time to 99% explored", "s", false, &TrialRow::time_to_99_s, &GroupAggregate::time_to_99_s},
      {"overlap_fraction", "overlap between robots", "", true, &TrialRow::overlap_fraction, &GroupAggregate::overlap_fraction},
      {"nees_mean", "NEES mean", "", false, &TrialRow::nees_mean, &GroupAggregate::nees_mean},
      {"nees_in_bounds_fraction", "NEES in 95% bounds", "", true, &TrialRow::nees_in_bounds_fraction,
       &GroupAggregate::nees_in_bounds_fraction},
      {"association_precision", "association precision", "", true, &TrialRow::association_precision,
       &GroupAggregate::association_precision},
      {"association_recall", "association recall", "", true, &TrialRow::association_recall,
       &GroupAggregate::association_recall},
      {"association_true", "true matches", "", false, &TrialRow::association_true, &GroupAggregate::association_true},
      {"association_false", "false matches", "", false, &TrialRow::association_false, &GroupAggregate::association_false},
      {"association_missed", "missed matches", "", false, &TrialRow::association_missed, &GroupAggregate::association_missed},
      {"association_duplicates", "duplicate landmarks started", "", false, &TrialRow::association_duplicates,
       &GroupAggregate::association_duplicates},
      {"landmarks_rejected_full", "landmarks rejected (map full)", "", false, &TrialRow::landmarks_rejected_full,
       &GroupAggregate::landmarks_rejected_full},
  };
  return infos;
}

const MetricInfo& metric_info(const std::string& name) {
  for (const MetricInfo& m : metric_infos())
    if (name == m.name) return m;
  assert(false && "unknown metric");
  return metric_infos().front();
}

std::vector<double> metric_values(const Dataset& data, const GroupAggregate& group, double TrialRow::*field) {
  std::vector<double> out;
  out.reserve(group.finished_rows.size());
  for (std::size_t i : group.finished_rows) out.push_back(data.trials[i].*field);
  return out;
}

std::vector<GroupAggregate> aggregate(const Dataset& data) {
  std::map<GroupKey, GroupAggregate> groups;
  for (std::size_t i = 0; i < data.trials.size(); ++i) {
    const TrialRow& t = data.trials[i];
    GroupKey key{t.scenario, t.slam, t.planner, t.robots};
    GroupAggregate& g = groups[key];
    g.key = key;
    g.rows.push_back(i);
    ++g.trials;
    g.completed += t.completed();
    if (t.status == "finished") {
      ++g.finished;
      g.finished_rows.push_back(i);
    } else {
      ++g.failed;
    }
  }
  std::vector<GroupAggregate> out;
  out.reserve(groups.size());
  for (auto& [key, g] : groups) {
    g.completion_rate = static_cast<double>(g.completed) / g.trials;
    g.completion_ci = wilson_interval(g.completed, g.trials);
    // every metric here is a non-negative time, length, count, error or NEES, or a fraction
    for (const MetricInfo& m : metric_infos())
      g.*m.group_field = summarize(metric_values(data, g, m.trial_field), Range{0.0, m.percent ? 1.0 : INFINITY});
    g.reached_90 = g.time_to_90_s.n;
    g.reached_99 = g.time_to_99_s.n;
    g.explored_band = explored_band(data, g.finished_rows);
    g.nees_over_time = nees_over_time(data, g.finished_rows);
    out.push_back(std::move(g));
  }
  return out;
}

}  // namespace explora::report

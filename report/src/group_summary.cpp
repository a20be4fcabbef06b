#include "explora/report/group_summary.h"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <tuple>

namespace explora::report {

namespace {

// mean of the finite values; NaN when there is none
double mean_of(const std::vector<double>& v) {
  double sum = 0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) sum += x, ++n;
  return n ? sum / n : NAN;
}

}  // namespace

std::vector<GroupSummary> summarize_groups(const Store& store) {
  struct Sums {
    GroupSummary g;
    std::vector<double> times, explored, path;
  };
  std::map<std::tuple<std::string, std::string, std::string, int>, Sums> groups;
  for (const StoredTrial& t : store.trials()) {
    if (t.status != "finished" && t.status != "failed") continue;
    Sums& s = groups[{t.scenario_name, t.slam, t.planner, t.robots}];
    s.g.scenario = t.scenario_name;
    s.g.slam = t.slam;
    s.g.planner = t.planner;
    s.g.robots = t.robots;
    ++s.g.trials;
    if (t.status != "finished") continue;
    const TrialMetrics m = t.result().metrics;  // a number not recorded is NaN: absent, never zero
    s.g.completed += t.termination == "done";
    s.times.push_back(m.exploration_time_s);
    s.explored.push_back(m.explored_fraction);
    s.path.push_back(m.path_length_total_m);
  }
  std::vector<GroupSummary> out;
  for (auto& [key, s] : groups) {
    if (!s.times.empty()) {
      const double mean = mean_of(s.times);
      double ss = 0;
      int n = 0;
      for (double t : s.times)
        if (std::isfinite(t)) ss += (t - mean) * (t - mean), ++n;
      s.g.exploration_time_mean_s = mean;
      s.g.exploration_time_std_s = n > 1 ? std::sqrt(ss / (n - 1)) : 0.0;
      s.g.explored_fraction_mean = mean_of(s.explored);
      s.g.path_length_mean_m = mean_of(s.path);
    }
    out.push_back(s.g);
  }
  return out;
}

std::string format_group_table(const std::vector<GroupSummary>& groups) {
  std::string out = fmt::format("{:<10} {:<5} {:<17} {:>2} {:>6} {:>5} {:>10} {:>9} {:>9} {:>9}\n", "scenario", "slam",
                                "planner", "N", "trials", "done", "time [s]", "std [s]", "explored", "path [m]");
  for (const auto& g : groups)
    out += fmt::format("{:<10} {:<5} {:<17} {:>2} {:>6} {:>5} {:>10.1f} {:>9.1f} {:>8.1f}% {:>9.1f}\n", g.scenario, g.slam,
                       g.planner, g.robots, g.trials, g.completed, g.exploration_time_mean_s, g.exploration_time_std_s,
                       100.0 * g.explored_fraction_mean, g.path_length_mean_m);
  return out;
}

}  // namespace explora::report

#include "explora/report/group_summary.h"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <tuple>

namespace explora::report {

std::vector<GroupSummary> summarize_groups(const Store& store) {
  struct Sums {
    GroupSummary g;
    std::vector<double> times;
    double explored = 0, path = 0;
    int finished = 0;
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
    const auto j = nlohmann::json::parse(t.metrics_json);
    ++s.finished;
    s.g.completed += t.termination == "done";
    s.times.push_back(j.value("exploration_time_s", 0.0));
    s.explored += j["explored_fraction"].is_number() ? j["explored_fraction"].get<double>() : 0.0;
    s.path += j.value("path_length_m", 0.0);
  }
  std::vector<GroupSummary> out;
  for (auto& [key, s] : groups) {
    if (s.finished > 0) {
      double sum = 0;
      for (double t : s.times) sum += t;
      const double mean = sum / s.finished;
      double ss = 0;
      for (double t : s.times) ss += (t - mean) * (t - mean);
      s.g.exploration_time_mean_s = mean;
      s.g.exploration_time_std_s = s.finished > 1 ? std::sqrt(ss / (s.finished - 1)) : 0.0;
      s.g.explored_fraction_mean = s.explored / s.finished;
      s.g.path_length_mean_m = s.path / s.finished;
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

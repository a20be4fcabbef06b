#include "explora/report/baseline.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "explora/report/format.h"

namespace explora::report {

namespace {

const MetricInfo kCompletionRate{"completion_rate", "completion rate", "", true, nullptr, nullptr};

}  // namespace

int BaselineComparison::changed_count() const {
  return static_cast<int>(std::count_if(changes.begin(), changes.end(), [](const BaselineChange& c) { return c.changed; }));
}

bool lower_is_better(const std::string& metric) {
  return metric != "completion_rate" && metric != "explored_fraction" && metric != "occupancy_accuracy" &&
         metric != "nees_in_bounds_fraction";
}

BaselineComparison compare_with_baseline(const std::vector<GroupAggregate>& current,
                                         const std::vector<GroupAggregate>& baseline) {
  BaselineComparison out;
  std::map<GroupKey, const GroupAggregate*> before;
  for (const GroupAggregate& g : baseline) before[g.key] = &g;
  std::map<GroupKey, bool> matched;
  for (const GroupAggregate& now : current) {
    const auto it = before.find(now.key);
    if (it == before.end()) {
      out.only_current.push_back(now.key);
      continue;
    }
    matched[now.key] = true;
    const GroupAggregate& then = *it->second;
    for (const char* name : kBaselineMetrics) {
      BaselineChange c;
      c.key = now.key;
      c.metric = name;
      const bool rate = c.metric == "completion_rate";
      const MetricInfo& m = rate ? kCompletionRate : metric_info(name);
      if (rate) {
        c.baseline_n = then.trials;
        c.current_n = now.trials;
        c.baseline_value = then.completion_rate;
        c.baseline_ci = then.completion_ci;
        c.current_value = now.completion_rate;
      } else {
        const Summary& b = then.*m.group_field;
        const Summary& a = now.*m.group_field;
        if (b.n == 0 || a.n == 0) continue;
        c.baseline_n = b.n;
        c.current_n = a.n;
        c.baseline_value = b.mean;
        c.baseline_ci = {b.ci_low, b.ci_high};
        c.current_value = a.mean;
      }
      // without an interval (fewer than 3 baseline trials) any difference is beyond it
      const double lo = std::isfinite(c.baseline_ci.low) ? c.baseline_ci.low : c.baseline_value;
      const double hi = std::isfinite(c.baseline_ci.high) ? c.baseline_ci.high : c.baseline_value;
      c.changed = c.current_value < lo || c.current_value > hi;
      c.better = lower_is_better(c.metric) ? c.current_value < c.baseline_value : c.current_value > c.baseline_value;
      const std::string verdict = !c.changed ? "within the baseline's interval" : (c.better ? "better" : "worse");
      const std::string ci = std::isfinite(c.baseline_ci.low)
                                 ? fmt::format("baseline 95% CI {} to {}", format_value(c.baseline_ci.low, m),
                                               format_value(c.baseline_ci.high, m))
                                 : fmt::format("baseline has no interval: {} trial{}, fewer than {}", c.baseline_n,
                                               c.baseline_n == 1 ? "" : "s", kMinValuesForInterval);
      c.sentence = fmt::format("{} with {} on {} ({}): {} {} -> {}, {} ({})", now.key.planner, format_robots(now.key.robots),
                               now.key.scenario, now.key.slam, m.title, format_value(c.baseline_value, m),
                               format_value(c.current_value, m), verdict, ci);
      out.changes.push_back(std::move(c));
    }
  }
  for (const GroupAggregate& g : baseline)
    if (!matched.count(g.key)) out.only_baseline.push_back(g.key);
  return out;
}

}  // namespace explora::report

#include "explora/report/comparison.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "explora/report/format.h"

namespace explora::report {

namespace {

std::string sentence(const Comparison& c, const MetricInfo& m) {
  const std::string values = fmt::format("{} vs {}, {}", format_value(c.mean_a, m), format_value(c.mean_b, m), format_p(c.p_holm));
  const std::string robots = format_robots(c.a.robots);
  if (!c.significant)
    return fmt::format("{} and {} do not differ clearly in {} with {}: {}", c.a.planner, c.b.planner, m.title, robots, values);
  const char* verb = c.metric == std::string("exploration_time_s") ? "faster than" : "more accurate than";
  return fmt::format("{} is {} {} with {}: {}", c.a.planner, verb, c.b.planner, robots, values);
}

}  // namespace

std::vector<Comparison> compare_strategies(const Dataset& data, const std::vector<GroupAggregate>& groups,
                                           const ComparisonOptions& options) {
  // groups sharing scenario, slam and team size, in key order (planner name)
  std::map<std::tuple<std::string, std::string, int>, std::vector<const GroupAggregate*>> cells;
  for (const GroupAggregate& g : groups) cells[{g.key.scenario, g.key.slam, g.key.robots}].push_back(&g);
  std::vector<Comparison> out;
  for (const auto& [cell, members] : cells)
    for (const char* metric_name : kComparedMetrics) {
      const MetricInfo& m = metric_info(metric_name);
      for (std::size_t i = 0; i < members.size(); ++i)
        for (std::size_t j = i + 1; j < members.size(); ++j) {
          const GroupAggregate* ga = members[i];
          const GroupAggregate* gb = members[j];
          const Summary* sa = &(ga->*m.group_field);
          const Summary* sb = &(gb->*m.group_field);
          if (sa->n < 2 || sb->n < 2) continue;
          if (sb->mean < sa->mean) std::swap(ga, gb), std::swap(sa, sb);
          Comparison c;
          c.metric = metric_name;
          c.a = ga->key;
          c.b = gb->key;
          c.n_a = sa->n;
          c.n_b = sb->n;
          c.mean_a = sa->mean;
          c.mean_b = sb->mean;
          c.median_a = sa->median;
          c.median_b = sb->median;
          const std::vector<double> va = metric_values(data, *ga, m.trial_field);
          const std::vector<double> vb = metric_values(data, *gb, m.trial_field);
          c.test = mann_whitney_u(va, vb);
          c.difference = bootstrap_mean_difference(va, vb, 0.95, options.bootstrap_resamples, options.seed);
          out.push_back(std::move(c));
        }
    }
  // Holm within each metric's family
  for (const char* metric_name : kComparedMetrics) {
    std::vector<double> p;
    std::vector<Comparison*> family;
    for (Comparison& c : out)
      if (c.metric == metric_name) p.push_back(c.test.p), family.push_back(&c);
    const std::vector<double> adjusted = holm_adjust(p);
    for (std::size_t k = 0; k < family.size(); ++k) {
      family[k]->p_holm = adjusted[k];
      family[k]->significant = adjusted[k] < options.alpha;
    }
  }
  for (Comparison& c : out) c.sentence = sentence(c, metric_info(c.metric));
  return out;
}

}  // namespace explora::report

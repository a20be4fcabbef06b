#include "explora/report/figures.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "explora/report/chi_square.h"
#include "explora/report/format.h"

namespace explora::report {

namespace {

std::string slug(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(c)) : (c == '-' ? '-' : '_');
  return out;
}

BarChart bars(const std::vector<const GroupAggregate*>& groups, const std::vector<std::string>& planners,
              const std::vector<int>& sizes, const MetricInfo& m, const std::string& title) {
  BarChart c;
  c.title = title;
  c.x_label = "team size (robots)";
  c.y_label = fmt::format("{} [{}] (mean, 95% CI)", m.title, m.unit);
  for (int n : sizes) c.categories.push_back(std::to_string(n));
  for (const std::string& planner : planners) {
    BarSeries s;
    s.name = planner;
    for (int n : sizes) {
      const GroupAggregate* g = nullptr;
      for (const GroupAggregate* x : groups)
        if (x->key.planner == planner && x->key.robots == n) g = x;
      const Summary* v = g ? &(g->*m.group_field) : nullptr;
      s.value.push_back(v ? v->mean : NAN);
      s.low.push_back(v ? v->ci_low : NAN);
      s.high.push_back(v ? v->ci_high : NAN);
    }
    c.series.push_back(std::move(s));
  }
  return c;
}

// the pose NEES of each strategy at team size n over time, or no series when none has a NEES
BandChart nees_chart(const std::vector<const GroupAggregate*>& members, int n, const std::string& section) {
  BandChart c;
  c.title = fmt::format("Pose NEES over time, {} ({})", format_robots(n), section);
  c.x_label = "simulated time [s]";
  c.y_label = "pose NEES, mean over trials and robots (log)";
  c.log_y = true;
  c.reference = kPoseDof;
  c.reference_label = fmt::format("consistent: {}", kPoseDof);
  for (const GroupAggregate* g : members) {
    const NeesOverTime& e = g->nees_over_time;
    if (g->key.robots != n || e.empty()) continue;
    c.series.push_back({g->key.planner, e.time_s, e.mean, e.low, e.high});
  }
  return c;
}

std::string nees_caption() {
  const Interval one = nees_band(1);
  return fmt::format(
      "Pose NEES (x, y, heading) over simulated time: at each of {} times the mean over the finished trials' robots of "
      "each trial's latest step at or before it (trials that have ended leave the mean); band: the two-sided 95% "
      "chi-square band of a mean of K independent 3-dof NEES values, [chi2_3K(0.025) / K, chi2_3K(0.975) / K], K the "
      "robot NEES values averaged at that time ({:.3g} to {:.3g} for K = 1); dashed: {}, the mean of a consistent "
      "filter. The trials share no trajectory, so this checks the average time by time; it is not the Monte-Carlo "
      "test of `explora consistency`, which reruns one trajectory with fresh noise.",
      kNeesPoints + 1, one.low, one.high, kPoseDof);
}

}  // namespace

std::vector<Figure> make_figures(const Dataset& data, const std::vector<GroupAggregate>& groups) {
  std::map<std::pair<std::string, std::string>, std::vector<const GroupAggregate*>> panels;
  for (const GroupAggregate& g : groups) panels[{g.key.scenario, g.key.slam}].push_back(&g);
  std::vector<Figure> out;
  auto add = [&](const std::string& kind, const std::string& section_key, const std::string& section, std::string caption,
                 Chart chart) {
    out.push_back({fmt::format("fig{:02d}_{}_{}", out.size() + 1, kind, slug(section_key)), section, std::move(caption),
                   std::move(chart)});
  };
  const MetricInfo& time = metric_info("exploration_time_s");
  const MetricInfo& map_error = metric_info("map_error_rms_m");
  for (const auto& [panel, members] : panels) {
    const auto& [scenario, slam] = panel;
    const std::string section = fmt::format("{}, SLAM {}", scenario, slam);
    const std::string key = scenario + "_" + slam;
    std::set<std::string> planner_set;
    std::set<int> size_set;
    bool has_map_error = false;
    for (const GroupAggregate* g : members) {
      planner_set.insert(g->key.planner);
      size_set.insert(g->key.robots);
      has_map_error |= g->map_error_rms_m.n > 0;
    }
    const std::vector<std::string> planners(planner_set.begin(), planner_set.end());
    const std::vector<int> sizes(size_set.begin(), size_set.end());

    add("time", key, section,
        "Mean exploration time of the finished trials against team size, one bar per strategy; whiskers: 95% "
        "confidence interval of the mean (t distribution).",
        bars(members, planners, sizes, time, fmt::format("Exploration time vs team size ({})", section)));
    if (has_map_error)
      add("maperror", key, section,
          "Mean landmark map error (RMS) of the finished trials against team size; whiskers: 95% confidence interval.",
          bars(members, planners, sizes, map_error, fmt::format("Map error vs team size ({})", section)));

    BoxChart box;
    box.title = fmt::format("Exploration time per strategy and team size ({})", section);
    box.y_label = "exploration time [s]";
    box.series_names = planners;
    for (std::size_t p = 0; p < planners.size(); ++p)
      for (const GroupAggregate* g : members)
        if (g->key.planner == planners[p])
          box.boxes.push_back({fmt::format("{} ({})", planners[p], g->key.robots), static_cast<int>(p),
                               metric_values(data, *g, time.trial_field)});
    add("box", key, section,
        "Exploration time of every finished trial: box from the first to the third quartile, line at the median, "
        "whiskers to the furthest trial within 1.5 interquartile ranges, dots beyond.",
        box);

    ScatterChart scatter;
    scatter.title = fmt::format("Exploration time vs {} ({})", has_map_error ? "map error" : "occupancy error", section);
    scatter.x_label = "mean exploration time [s]";
    scatter.y_label = has_map_error ? "mean map error RMS [m]" : "mean occupancy error (1 - accuracy)";
    scatter.series_names = planners;
    for (const GroupAggregate* g : members) {
      const auto p = std::find(planners.begin(), planners.end(), g->key.planner) - planners.begin();
      const double y = has_map_error ? g->map_error_rms_m.mean : 1.0 - g->occupancy_accuracy.mean;
      scatter.points.push_back({g->exploration_time_s.mean, y, static_cast<int>(p), fmt::format("{}", g->key.robots)});
    }
    add("pareto", key, section,
        std::string("Each point is one strategy and team size (the number beside it): mean exploration time against mean ") +
            (has_map_error ? "map error" : "occupancy error") +
            "; the dashed line joins the Pareto front, the groups no other group beats in both.",
        scatter);

    for (int n : sizes) {
      BandChart band;
      band.title = fmt::format("Explored fraction over time, {} ({})", n == 1 ? "1 robot" : std::to_string(n) + " robots", section);
      band.x_label = "simulated time [s]";
      band.y_label = "explored fraction";
      band.percent = true;
      for (const GroupAggregate* g : members) {
        if (g->key.robots != n) continue;
        const ExploredBand& e = g->explored_band;
        band.series.push_back({g->key.planner, e.time_s, e.median, e.q25, e.q75});
      }
      add(fmt::format("explored{}", n), key, section,
          "Explored fraction of the reachable free space over simulated time: median over the finished trials, band "
          "from the first to the third quartile (a trial that has ended holds its last value).",
          band);
      if (BandChart nees = nees_chart(members, n, section); !nees.series.empty())
        add(fmt::format("nees{}", n), key, section, nees_caption(), std::move(nees));
    }
  }
  return out;
}

}  // namespace explora::report

#include "explora/report/tables.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "explora/report/chi_square.h"
#include "explora/report/format.h"

namespace explora::report {

namespace {

std::string ci(const Summary& s, const MetricInfo& m) {
  if (s.n > 0 && s.n < kMinValuesForInterval) return fmt::format("none (n < {})", kMinValuesForInterval);
  if (!std::isfinite(s.ci_low)) return "\u2013";
  return fmt::format("{} to {}", format_number(s.ci_low, m), format_number(s.ci_high, m));
}

std::string rank(double r) { return std::isfinite(r) ? fmt::format("{:.2f}", r) : "\u2013"; }

}  // namespace

Table ranking_table(const Report& report) {
  Table t;
  t.id = "ranking";
  t.title = "Ranking";
  t.note = "Per scenario and SLAM back end, strategies ordered by their mean rank over the team sizes (rank 1: the "
           "lowest mean exploration time at that team size; map-error rank breaks ties). Wins and losses count "
           "significant pairwise comparisons (Holm-corrected p < 0.05).";
  t.header = {"scenario", "slam", "#", "strategy", "mean rank (time)", "mean rank (map error)", "team sizes", "trials",
              "completed", "wins", "losses"};
  t.numeric = {false, false, true, false, true, true, true, true, true, true, true};
  for (const RankingRow& r : report.ranking)
    t.rows.push_back({r.scenario, r.slam, std::to_string(r.position), r.planner, rank(r.mean_rank_time),
                      rank(r.mean_rank_error), std::to_string(r.team_sizes), std::to_string(r.trials),
                      format_percent(r.completion_rate), std::to_string(r.wins), std::to_string(r.losses)});
  return t;
}

Table exploration_table(const Report& report) {
  Table t;
  t.id = "exploration";
  t.title = "Aggregates: exploration";
  t.note = "Per group the finished trials (failed ones count in trials and completion only). Times in simulated "
           "seconds; 95% CI of the mean from the t distribution; time to 90% / 99%: mean over the trials that reached "
           "it (how many in brackets).";
  t.header = {"scenario", "slam", "strategy", "N", "trials", "failed", "completed", "time mean [s]", "median",
              "std",      "95% CI", "to 90% [s]", "to 99% [s]", "explored", "path [m]", "overlap", "collisions"};
  t.numeric = {false, false, false, true, true, true, true, true, true, true, true, true, true, true, true, true, true};
  const MetricInfo& time = metric_info("exploration_time_s");
  for (const GroupAggregate& g : report.groups) {
    t.rows.push_back({g.key.scenario, g.key.slam, g.key.planner, std::to_string(g.key.robots), std::to_string(g.trials),
                      std::to_string(g.failed), format_percent(g.completion_rate),
                      format_number(g.exploration_time_s.mean, time), format_number(g.exploration_time_s.median, time),
                      format_number(g.exploration_time_s.std, time), ci(g.exploration_time_s, time),
                      fmt::format("{} ({})", format_number(g.time_to_90_s.mean, time), g.reached_90),
                      fmt::format("{} ({})", format_number(g.time_to_99_s.mean, time), g.reached_99),
                      format_value(g.explored_fraction.mean, metric_info("explored_fraction")),
                      format_number(g.path_length_m.mean, metric_info("path_length_m")),
                      format_value(g.overlap_fraction.mean, metric_info("overlap_fraction")),
                      format_number(g.collisions.mean, metric_info("collisions"))});
  }
  return t;
}

Table mapping_table(const Report& report) {
  Table t;
  t.id = "mapping";
  t.title = "Aggregates: mapping and estimation";
  t.note = "Means over the finished trials; an en dash where the back end reports no value (SLAM none has no "
           "landmark map). mrxt: the original tool's map error, sqrt(mean |e|). The filter's consistency (NEES) and "
           "its data association are in the next table.";
  t.header = {"scenario", "slam", "strategy", "N", "map RMS [m]", "95% CI", "map mean [m]", "mrxt", "ATE RMS [m]",
              "occupancy acc."};
  t.numeric = {false, false, false, true, true, true, true, true, true, true};
  for (const GroupAggregate& g : report.groups) {
    const MetricInfo& rms = metric_info("map_error_rms_m");
    t.rows.push_back({g.key.scenario, g.key.slam, g.key.planner, std::to_string(g.key.robots),
                      format_number(g.map_error_rms_m.mean, rms), ci(g.map_error_rms_m, rms),
                      format_number(g.map_error_mean_m.mean, metric_info("map_error_mean_m")),
                      format_number(g.map_error_mrxt.mean, metric_info("map_error_mrxt")),
                      format_number(g.ate_rms_m.mean, metric_info("ate_rms_m")),
                      format_value(g.occupancy_accuracy.mean, metric_info("occupancy_accuracy"))});
  }
  return t;
}

Table consistency_table(const Report& report) {
  const Interval bound = nees_band(1);
  const std::string bounds = fmt::format("[{:.3g}, {:.3g}]", bound.low, bound.high);
  // the map-full column only where some trial hit the cap: elsewhere it would be a column of zeros
  bool map_full = false;
  for (const GroupAggregate& g : report.groups) map_full |= g.landmarks_rejected_full.max > 0;
  Table t;
  t.id = "consistency";
  t.title = "Aggregates: consistency and data association";
  t.note = fmt::format(
      "Means over the finished trials of the groups with a SLAM back end; an en dash where a value is undefined. NEES "
      "mean: the pose NEES (x, y, heading: {0} dof) per robot-step; a consistent filter averages {0}. NEES in {1}: the "
      "robot-steps whose pose NEES lies inside the two-sided 95% chi-square({0}) bounds {1}; a consistent filter has "
      "95% of them there. Association against the true landmark ids, summed over each trial's steps: precision = true "
      "/ (true + false matches), recall = true / (true + missed matches)",
      kPoseDof, bounds);
  t.note += map_full ? "; map full: new landmarks refused because the state held slam.*.max_landmarks (mean per trial)."
                     : ".";
  t.header = {"scenario", "slam", "strategy", "N", fmt::format("NEES mean (consistent: {})", kPoseDof), "95% CI",
              fmt::format("NEES in {} (consistent: 95%)", bounds), "assoc. precision", "assoc. recall", "false matches",
              "missed matches"};
  t.numeric = {false, false, false, true, true, true, true, true, true, true, true};
  if (map_full) {
    t.header.push_back("map full");
    t.numeric.push_back(true);
  }
  const MetricInfo& nees = metric_info("nees_mean");
  for (const GroupAggregate& g : report.groups) {
    if (g.key.slam == "none") continue;
    std::vector<std::string> row = {
        g.key.scenario, g.key.slam, g.key.planner, std::to_string(g.key.robots), format_number(g.nees_mean.mean, nees),
        ci(g.nees_mean, nees), format_value(g.nees_in_bounds_fraction.mean, metric_info("nees_in_bounds_fraction")),
        format_value(g.association_precision.mean, metric_info("association_precision")),
        format_value(g.association_recall.mean, metric_info("association_recall")),
        format_number(g.association_false.mean, metric_info("association_false")),
        format_number(g.association_missed.mean, metric_info("association_missed"))};
    if (map_full) row.push_back(format_number(g.landmarks_rejected_full.mean, metric_info("landmarks_rejected_full")));
    t.rows.push_back(std::move(row));
  }
  return t;
}

Table tests_table(const Report& report) {
  Table t;
  t.id = "tests";
  t.title = "Pairwise tests";
  t.note = "Two-sided Mann-Whitney U test per pair of strategies with the same scenario, SLAM back end and team size "
           "(exact p without ties and with at most 30 trials a side, else the normal approximation with tie "
           "correction); Holm's correction over all tests of a metric; bootstrap 95% interval (2000 resamples, fixed "
           "seed) of the difference of means A - B.";
  t.header = {"metric", "scenario", "slam", "N", "A (better mean)", "B", "n A", "n B", "mean A", "mean B", "U", "p",
              "p Holm", "A - B 95% CI"};
  t.numeric = {false, false, false, true, false, false, true, true, true, true, true, true, true, true};
  for (const Comparison& c : report.comparisons) {
    const MetricInfo& m = metric_info(c.metric);
    t.rows.push_back({m.title, c.a.scenario, c.a.slam, std::to_string(c.a.robots), c.a.planner, c.b.planner,
                      std::to_string(c.n_a), std::to_string(c.n_b), format_number(c.mean_a, m), format_number(c.mean_b, m),
                      fmt::format("{:g}", c.test.u), fmt::format("{:.4f}{}", c.test.p, c.test.exact ? " (exact)" : ""),
                      fmt::format("{:.4f}", c.p_holm),
                      std::isfinite(c.difference.low)
                          ? fmt::format("{} to {}", format_number(c.difference.low, m), format_number(c.difference.high, m))
                          : "\u2013"});
    t.flagged.push_back(c.significant);
  }
  return t;
}

Table baseline_table(const Report& report) {
  Table t;
  t.id = "baseline";
  t.title = "Changes against the baseline";
  t.note = "A value is flagged CHANGED when this campaign's mean (or completion rate) lies outside the baseline's "
           "95% confidence interval (t interval of the mean; Wilson interval of the rate).";
  t.header = {"scenario", "slam", "strategy", "N", "metric", "baseline", "baseline 95% CI", "now", "verdict"};
  t.numeric = {false, false, false, true, false, true, true, true, false};
  static const MetricInfo rate{"completion_rate", "completion rate", "", true, nullptr, nullptr};
  for (const BaselineChange& c : report.baseline.changes) {
    const MetricInfo& m = c.metric == "completion_rate" ? rate : metric_info(c.metric);
    t.rows.push_back({c.key.scenario, c.key.slam, c.key.planner, std::to_string(c.key.robots), m.title,
                      format_value(c.baseline_value, m),
                      std::isfinite(c.baseline_ci.low)
                          ? fmt::format("{} to {}", format_value(c.baseline_ci.low, m), format_value(c.baseline_ci.high, m))
                          : "\u2013",
                      format_value(c.current_value, m), c.changed ? (c.better ? "CHANGED, better" : "CHANGED, worse") : "same"});
    t.flagged.push_back(c.changed);
  }
  return t;
}

Table failed_table(const Report& report) {
  Table t;
  t.id = "failed";
  t.title = "Failed trials";
  t.header = {"trial", "scenario", "slam", "strategy", "N", "seed", "reason", "database"};
  t.numeric = {false, false, false, false, true, true, false, false};
  for (const TrialRow& r : report.data.trials)
    if (r.status == "failed")
      t.rows.push_back({r.trial_id, r.scenario, r.slam, r.planner, std::to_string(r.robots), std::to_string(r.seed), r.reason,
                        r.source});
  return t;
}

std::vector<Finding> findings(const Report& report) {
  // the clear differences in full; the others, which are most of them with few seeds, as one
  // count per section (the pairwise-tests table lists every comparison)
  std::vector<Finding> out;
  std::vector<std::pair<std::string, int>> unclear;  // section, count, in first-seen order
  for (const Comparison& c : report.comparisons) {
    const std::string section = fmt::format("{}, SLAM {}", c.a.scenario, c.a.slam);
    if (c.significant) {
      out.push_back({section, c.sentence, true});
      continue;
    }
    auto it = std::find_if(unclear.begin(), unclear.end(), [&](const auto& u) { return u.first == section; });
    if (it == unclear.end()) unclear.emplace_back(section, 1);
    else ++it->second;
  }
  for (const auto& [section, count] : unclear)
    out.push_back({section,
                   fmt::format("{} other comparison{} show{} no clear difference (Holm-corrected p >= 0.05; see the "
                               "pairwise tests)",
                               count, count == 1 ? "" : "s", count == 1 ? "s" : ""),
                   false});
  std::stable_sort(out.begin(), out.end(), [&](const Finding& a, const Finding& b) {
    return a.section < b.section;
  });
  return out;
}

std::vector<std::string> method_notes(const Report&) {
  return {
      "Trials: finished and failed trials are read; trials still running are left out, and a trial id already read "
      "from an earlier database is skipped (equal ids mean equal inputs). Metric summaries are over the finished "
      "trials; a measured value a trial does not report (missing or null in metrics_json) is absent, never zero "
      "(a count an older build did not record reads as 0).",
      "Completion rate: trials that finished with termination 'done' over all finished and failed trials of the group, "
      "with a Wilson 95% interval.",
      "Confidence intervals of a mean: mean -+ t(0.975, n - 1) s / sqrt(n), s the sample standard deviation; none "
      "with a single trial. Medians of an even count are the mean of the middle two.",
      "Time to 90% / 99% explored: the simulated time of the first recorded step whose explored fraction is at least "
      "0.90 / 0.99; trials that never get there are counted apart and left out of the mean.",
      "Overlap between robots: of the team's true path length, the fraction travelled within the laser range "
      "(laser.range_max of the trial's configuration) of a point another robot had already been at, at an earlier "
      "step. 0 means no robot re-covered ground another robot had already scanned from close by; one robot has none.",
      "Pairwise comparisons: two-sided Mann-Whitney U test; exact p-values without ties and with at most 30 trials a "
      "side, else the normal approximation with tie and continuity correction; Holm's step-down correction over all "
      "comparisons of a metric in this report; a difference is called clear when the corrected p is below 0.05. The "
      "interval of the difference of means is a percentile bootstrap with 2000 resamples drawn from a fixed seed.",
      "Explored fraction over time: per group the median over its finished trials on 61 common time points, the band "
      "from the first to the third quartile; a trial that has ended holds its last value.",
      fmt::format("Pose NEES over time: per group and each of {} common times from 0 to the group's last step, every "
                  "finished trial still running contributes its latest team step at or before that time; the chart "
                  "shows the mean of those steps' robot NEES values and the two-sided 95% band of a mean of K "
                  "independent chi-square(3) values, [chi2_3K(0.025) / K, chi2_3K(0.975) / K], K the number of values "
                  "averaged. The trials do not share a trajectory, so this is a time-wise check of the average, not the "
                  "Monte-Carlo consistency test of `explora consistency` (one trajectory rerun with fresh noise).",
                  kNeesPoints + 1),
      "Baseline: a change is flagged when this campaign's mean lies outside the baseline's 95% interval.",
  };
}

}  // namespace explora::report

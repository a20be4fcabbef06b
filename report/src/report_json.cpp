#include "explora/report/report_json.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace explora::report {

namespace {

nlohmann::ordered_json number(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); }

nlohmann::ordered_json summary(const Summary& s) {
  return {{"n", s.n},           {"mean", number(s.mean)},       {"median", number(s.median)}, {"std", number(s.std)},
          {"ci_low", number(s.ci_low)}, {"ci_high", number(s.ci_high)}, {"min", number(s.min)},       {"max", number(s.max)}};
}

nlohmann::ordered_json key(const GroupKey& k) {
  return {{"scenario", k.scenario}, {"slam", k.slam}, {"planner", k.planner}, {"robots", k.robots}};
}

// the pose NEES over time with its chi-square band (nees_over_time.h); empty arrays without SLAM
nlohmann::ordered_json nees(const NeesOverTime& n) {
  nlohmann::ordered_json mean = nlohmann::ordered_json::array(), low = mean, high = mean;
  for (std::size_t k = 0; k < n.time_s.size(); ++k) {
    mean.push_back(number(n.mean[k]));
    low.push_back(number(n.low[k]));
    high.push_back(number(n.high[k]));
  }
  return {{"time_s", n.time_s}, {"mean", std::move(mean)}, {"low", std::move(low)}, {"high", std::move(high)},
          {"count", n.count}};
}

nlohmann::ordered_json groups(const std::vector<GroupAggregate>& gs) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const GroupAggregate& g : gs) {
    nlohmann::ordered_json j = key(g.key);
    j["trials"] = g.trials;
    j["finished"] = g.finished;
    j["failed"] = g.failed;
    j["completed"] = g.completed;
    j["completion_rate"] = number(g.completion_rate);
    j["completion_ci"] = {number(g.completion_ci.low), number(g.completion_ci.high)};
    j["reached_90"] = g.reached_90;
    j["reached_99"] = g.reached_99;
    nlohmann::ordered_json metrics;
    for (const MetricInfo& m : metric_infos()) metrics[m.name] = summary(g.*m.group_field);
    j["metrics"] = std::move(metrics);
    j["nees_over_time"] = nees(g.nees_over_time);
    out.push_back(std::move(j));
  }
  return out;
}

}  // namespace

nlohmann::ordered_json report_to_json(const Report& r) {
  nlohmann::ordered_json j;
  j["title"] = r.title;
  j["sources"] = r.data.sources;
  j["trials"] = r.data.trials.size();
  j["running_skipped"] = r.data.running_skipped;
  j["duplicates_skipped"] = r.data.duplicates_skipped;
  j["code_versions"] = r.data.code_versions;
  j["groups"] = groups(r.groups);
  nlohmann::ordered_json comparisons = nlohmann::ordered_json::array();
  for (const Comparison& c : r.comparisons)
    comparisons.push_back({{"metric", c.metric},
                           {"scenario", c.a.scenario},
                           {"slam", c.a.slam},
                           {"robots", c.a.robots},
                           {"a", c.a.planner},
                           {"b", c.b.planner},
                           {"n_a", c.n_a},
                           {"n_b", c.n_b},
                           {"mean_a", number(c.mean_a)},
                           {"mean_b", number(c.mean_b)},
                           {"median_a", number(c.median_a)},
                           {"median_b", number(c.median_b)},
                           {"u", c.test.u},
                           {"z", c.test.z},
                           {"p", c.test.p},
                           {"exact", c.test.exact},
                           {"p_holm", c.p_holm},
                           {"difference_ci", {number(c.difference.low), number(c.difference.high)}},
                           {"significant", c.significant},
                           {"sentence", c.sentence}});
  j["comparisons"] = std::move(comparisons);
  nlohmann::ordered_json ranking = nlohmann::ordered_json::array();
  for (const RankingRow& x : r.ranking)
    ranking.push_back({{"scenario", x.scenario},
                       {"slam", x.slam},
                       {"planner", x.planner},
                       {"position", x.position},
                       {"mean_rank_time", number(x.mean_rank_time)},
                       {"mean_rank_error", number(x.mean_rank_error)},
                       {"team_sizes", x.team_sizes},
                       {"trials", x.trials},
                       {"completion_rate", number(x.completion_rate)},
                       {"wins", x.wins},
                       {"losses", x.losses}});
  j["ranking"] = std::move(ranking);
  if (r.baseline_data) {
    nlohmann::ordered_json b;
    b["sources"] = r.baseline_data->sources;
    b["groups"] = groups(r.baseline_groups);
    nlohmann::ordered_json changes = nlohmann::ordered_json::array();
    for (const BaselineChange& c : r.baseline.changes) {
      nlohmann::ordered_json x = key(c.key);
      x["metric"] = c.metric;
      x["baseline_n"] = c.baseline_n;
      x["current_n"] = c.current_n;
      x["baseline"] = number(c.baseline_value);
      x["baseline_ci"] = {number(c.baseline_ci.low), number(c.baseline_ci.high)};
      x["current"] = number(c.current_value);
      x["changed"] = c.changed;
      x["better"] = c.better;
      x["sentence"] = c.sentence;
      changes.push_back(std::move(x));
    }
    b["changes"] = std::move(changes);
    b["changed"] = r.baseline.changed_count();
    nlohmann::ordered_json only_current = nlohmann::ordered_json::array(), only_baseline = nlohmann::ordered_json::array();
    for (const GroupKey& k : r.baseline.only_current) only_current.push_back(key(k));
    for (const GroupKey& k : r.baseline.only_baseline) only_baseline.push_back(key(k));
    b["only_current"] = std::move(only_current);
    b["only_baseline"] = std::move(only_baseline);
    j["baseline"] = std::move(b);
  } else {
    j["baseline"] = nullptr;
  }
  nlohmann::ordered_json figures = nlohmann::ordered_json::array();
  for (const Figure& f : r.figures)
    figures.push_back({{"id", f.id}, {"file", "charts/" + f.id + ".svg"}, {"title", chart_title(f.chart)}, {"section", f.section},
                       {"caption", f.caption}});
  j["figures"] = std::move(figures);
  nlohmann::ordered_json pictures = nlohmann::ordered_json::array();
  for (const Picture& p : r.pictures) {
    nlohmann::ordered_json x = key(p.key);
    x["trial_id"] = p.trial_id;
    x["source"] = p.source;
    x["exploration_time_s"] = number(p.exploration_time_s);
    x["thumbnail"] = p.thumbnail;
    x["viewer"] = p.viewer;
    x["note"] = p.note;
    pictures.push_back(std::move(x));
  }
  j["pictures"] = std::move(pictures);
  j["video"] = {{"trial_id", r.video.trial_id}, {"file", r.video.path}, {"note", r.video.note}};
  j["pdf_pages"] = r.pdf_pages;
  return j;
}

}  // namespace explora::report

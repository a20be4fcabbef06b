#include "explora/report/ranking.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

namespace explora::report {

namespace {

// ranks (1 = smallest) with ties averaged; NaN values get no rank
std::vector<double> average_ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (std::isfinite(v[i])) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> rank(v.size(), NAN);
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j < order.size() && v[order[j]] == v[order[i]]) ++j;
    for (std::size_t k = i; k < j; ++k) rank[order[k]] = 0.5 * static_cast<double>(i + 1 + j);
    i = j;
  }
  return rank;
}

}  // namespace

std::vector<RankingRow> rank_strategies(const std::vector<GroupAggregate>& groups, const std::vector<Comparison>& comparisons) {
  using Cell = std::tuple<std::string, std::string, int>;  // scenario, slam, robots
  std::map<Cell, std::vector<const GroupAggregate*>> cells;
  for (const GroupAggregate& g : groups) cells[{g.key.scenario, g.key.slam, g.key.robots}].push_back(&g);

  struct Acc {
    RankingRow row;
    double time_ranks = 0, error_ranks = 0;
    int time_n = 0, error_n = 0, completed = 0;
  };
  std::map<std::tuple<std::string, std::string, std::string>, Acc> acc;
  for (const auto& [cell, members] : cells) {
    std::vector<double> times, errors;
    for (const GroupAggregate* g : members) {
      times.push_back(g->exploration_time_s.mean);
      errors.push_back(g->map_error_rms_m.mean);
    }
    const std::vector<double> time_rank = average_ranks(times), error_rank = average_ranks(errors);
    for (std::size_t i = 0; i < members.size(); ++i) {
      const GroupAggregate& g = *members[i];
      Acc& a = acc[{g.key.scenario, g.key.slam, g.key.planner}];
      a.row.scenario = g.key.scenario;
      a.row.slam = g.key.slam;
      a.row.planner = g.key.planner;
      a.row.trials += g.trials;
      a.completed += g.completed;
      if (std::isfinite(time_rank[i])) a.time_ranks += time_rank[i], ++a.time_n, ++a.row.team_sizes;
      if (std::isfinite(error_rank[i])) a.error_ranks += error_rank[i], ++a.error_n;
    }
  }
  for (const Comparison& c : comparisons) {
    if (!c.significant) continue;
    ++acc[{c.a.scenario, c.a.slam, c.a.planner}].row.wins;
    ++acc[{c.b.scenario, c.b.slam, c.b.planner}].row.losses;
  }
  std::vector<RankingRow> rows;
  for (auto& [key, a] : acc) {
    a.row.mean_rank_time = a.time_n ? a.time_ranks / a.time_n : NAN;
    a.row.mean_rank_error = a.error_n ? a.error_ranks / a.error_n : NAN;
    a.row.completion_rate = a.row.trials ? static_cast<double>(a.completed) / a.row.trials : NAN;
    rows.push_back(a.row);
  }
  // strategies without a finished trial go last
  auto sort_key = [](const RankingRow& r) {
    return std::tuple{r.scenario, r.slam, std::isfinite(r.mean_rank_time) ? r.mean_rank_time : 1e300,
                      std::isfinite(r.mean_rank_error) ? r.mean_rank_error : 1e300, r.planner};
  };
  std::sort(rows.begin(), rows.end(), [&](const RankingRow& x, const RankingRow& y) { return sort_key(x) < sort_key(y); });
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const bool same_table = i > 0 && rows[i].scenario == rows[i - 1].scenario && rows[i].slam == rows[i - 1].slam;
    if (!same_table) {
      rows[i].position = 1;
    } else {
      const bool tie = rows[i].mean_rank_time == rows[i - 1].mean_rank_time &&
                       (rows[i].mean_rank_error == rows[i - 1].mean_rank_error ||
                        (std::isnan(rows[i].mean_rank_error) && std::isnan(rows[i - 1].mean_rank_error)));
      int first = 1;
      for (std::size_t k = i; k > 0 && rows[k - 1].scenario == rows[i].scenario && rows[k - 1].slam == rows[i].slam; --k) ++first;
      rows[i].position = tie ? rows[i - 1].position : first;
    }
  }
  return rows;
}

}  // namespace explora::report

#include "explora/report/statistics.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numeric>

#include "explora/chi_square.h"
#include "explora/rng.h"

namespace explora::report {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> finite(const std::vector<double>& v) {
  std::vector<double> out;
  out.reserve(v.size());
  for (double x : v)
    if (std::isfinite(x)) out.push_back(x);
  return out;
}

// continued fraction of the incomplete beta (modified Lentz), valid for x < (a + 1) / (a + b + 2)
double beta_continued_fraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double f = d;
  for (int m = 1; m <= 500; ++m) {
    const double m2 = 2.0 * m;
    double num = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + num * d;
    c = 1.0 + num / c;
    if (std::fabs(d) < kTiny) d = kTiny;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    f *= d * c;
    num = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + num * d;
    c = 1.0 + num / c;
    if (std::fabs(d) < kTiny) d = kTiny;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    f *= delta;
    if (std::fabs(delta - 1.0) < 1e-15) break;
  }
  return f;
}

}  // namespace

double quantile_sorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const double h = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

Summary summarize(const std::vector<double>& values, Range range) {
  std::vector<double> v = finite(values);
  Summary s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) {
    s.mean = s.median = s.std = s.ci_low = s.ci_high = s.min = s.max = kNaN;
    return s;
  }
  std::sort(v.begin(), v.end());
  const double n = static_cast<double>(v.size());
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / n;
  s.median = quantile_sorted(v, 0.5);
  s.min = v.front();
  s.max = v.back();
  if (v.size() < 2) {
    s.std = s.ci_low = s.ci_high = kNaN;
    return s;
  }
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(ss / (n - 1.0));
  if (s.n < kMinValuesForInterval) {
    s.ci_low = s.ci_high = kNaN;
    return s;
  }
  const double half = student_t_quantile(0.975, n - 1.0) * s.std / std::sqrt(n);
  s.ci_low = std::max(s.mean - half, range.low);
  s.ci_high = std::min(s.mean + half, range.high);
  return s;
}

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

double incomplete_beta(double a, double b, double x) {
  assert(a > 0 && b > 0);
  if (x <= 0) return 0.0;
  if (x >= 1) return 1.0;
  const double log_front = log_gamma(a + b) - log_gamma(a) - log_gamma(b) + a * std::log(x) + b * std::log1p(-x);
  if (x < (a + 1.0) / (a + b + 2.0)) return std::exp(log_front) * beta_continued_fraction(a, b, x) / a;
  return 1.0 - std::exp(log_front) * beta_continued_fraction(b, a, 1.0 - x) / b;
}

double student_t_cdf(double t, double df) {
  assert(df > 0);
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  const double tail = 0.5 * incomplete_beta(df / 2.0, 0.5, df / (df + t * t));
  return t >= 0 ? 1.0 - tail : tail;
}

double student_t_quantile(double p, double df) {
  assert(p > 0 && p < 1 && df > 0);
  if (p == 0.5) return 0.0;
  if (p < 0.5) return -student_t_quantile(1.0 - p, df);
  double lo = 0.0, hi = 1.0;
  while (student_t_cdf(hi, df) < p) hi *= 2.0;
  // bisection: the cdf is monotone, 200 halvings reach the double resolution of any bracket
  for (int i = 0; i < 200 && hi - lo > 1e-13 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_t_cdf(mid, df) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Interval wilson_interval(int successes, int trials) {
  if (trials <= 0) return {kNaN, kNaN};
  const double z = 1.959963984540054, n = trials, p = successes / n;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

MannWhitney mann_whitney_u(const std::vector<double>& a_in, const std::vector<double>& b_in) {
  const std::vector<double> a = finite(a_in), b = finite(b_in);
  MannWhitney r;
  const std::size_t m = a.size(), n = b.size();
  if (m == 0 || n == 0) return r;
  // mid-ranks of the pooled sample; tie groups feed the variance correction
  std::vector<std::pair<double, int>> pooled;
  for (double x : a) pooled.push_back({x, 0});
  for (double y : b) pooled.push_back({y, 1});
  std::sort(pooled.begin(), pooled.end());
  const std::size_t total = pooled.size();
  double rank_sum_a = 0, tie_term = 0;
  for (std::size_t i = 0; i < total;) {
    std::size_t j = i;
    while (j < total && pooled[j].first == pooled[i].first) ++j;
    const double mid_rank = 0.5 * static_cast<double>(i + 1 + j);
    const double t = static_cast<double>(j - i);
    tie_term += t * t * t - t;
    for (std::size_t k = i; k < j; ++k)
      if (pooled[k].second == 0) rank_sum_a += mid_rank;
    i = j;
  }
  const double dm = static_cast<double>(m), dn = static_cast<double>(n), dN = dm + dn;
  r.u = rank_sum_a - dm * (dm + 1) / 2;
  if (tie_term == 0 && m <= 30 && n <= 30) {
    // exact null distribution: count[i][j][u] arrangements of i a's and j b's with statistic u;
    // the largest value is either an a (beating all j b's) or a b
    std::vector<std::vector<std::vector<double>>> count(m + 1, std::vector<std::vector<double>>(n + 1));
    for (std::size_t i = 0; i <= m; ++i)
      for (std::size_t j = 0; j <= n; ++j) {
        auto& c = count[i][j];
        c.assign(i * j + 1, 0.0);
        if (i == 0 || j == 0) {
          c[0] = 1;
          continue;
        }
        const auto& with_a = count[i - 1][j];
        const auto& with_b = count[i][j - 1];
        for (std::size_t u = 0; u < with_a.size(); ++u) c[u + j] += with_a[u];
        for (std::size_t u = 0; u < with_b.size(); ++u) c[u] += with_b[u];
      }
    const auto& dist = count[m][n];
    const double all = std::accumulate(dist.begin(), dist.end(), 0.0);
    const auto u = static_cast<std::size_t>(std::llround(r.u));
    double below = 0, above = 0;
    for (std::size_t k = 0; k < dist.size(); ++k) {
      if (k <= u) below += dist[k];
      if (k >= u) above += dist[k];
    }
    r.p = std::min(1.0, 2.0 * std::min(below, above) / all);
    r.exact = true;
    return r;
  }
  const double variance = dm * dn / 12.0 * ((dN + 1) - tie_term / (dN * (dN - 1)));
  if (variance <= 0) return r;  // every value tied: no evidence either way
  const double d = r.u - dm * dn / 2;
  r.z = std::copysign(std::max(std::fabs(d) - 0.5, 0.0), d) / std::sqrt(variance);
  r.p = std::min(1.0, std::erfc(std::fabs(r.z) / std::sqrt(2.0)));
  return r;
}

std::vector<double> holm_adjust(const std::vector<double>& p) {
  const std::size_t m = p.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return p[i] < p[j]; });
  std::vector<double> out(m);
  double running = 0;
  for (std::size_t k = 0; k < m; ++k) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - k) * p[order[k]]));
    out[order[k]] = running;
  }
  return out;
}

Interval bootstrap_mean_difference(const std::vector<double>& a_in, const std::vector<double>& b_in, double level,
                                   int resamples, std::uint64_t seed) {
  const std::vector<double> a = finite(a_in), b = finite(b_in);
  if (a.empty() || b.empty() || resamples < 1) return {kNaN, kNaN};
  Rng rng(seed);
  std::vector<double> diffs(static_cast<std::size_t>(resamples));
  for (double& d : diffs) {
    double sa = 0, sb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) sa += a[rng.uniform_index(a.size())];
    for (std::size_t i = 0; i < b.size(); ++i) sb += b[rng.uniform_index(b.size())];
    d = sa / static_cast<double>(a.size()) - sb / static_cast<double>(b.size());
  }
  std::sort(diffs.begin(), diffs.end());
  const double tail = (1.0 - level) / 2.0;
  return {quantile_sorted(diffs, tail), quantile_sorted(diffs, 1.0 - tail)};
}

}  // namespace explora::report

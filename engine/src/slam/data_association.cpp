#include "slam/data_association.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <tuple>

namespace explora {

void validate_association_quantiles(Validator& check, double gate_quantile, double new_landmark_quantile) {
  check.require(gate_quantile > 0.0 && gate_quantile < 1.0, "gate_quantile", Validator::str(gate_quantile),
                "must be in (0, 1)");
  check.require(new_landmark_quantile > 0.0 && new_landmark_quantile < 1.0, "new_landmark_quantile",
                Validator::str(new_landmark_quantile), "must be in (0, 1)");
  check.require(new_landmark_quantile >= gate_quantile, "new_landmark_quantile", Validator::str(new_landmark_quantile),
                "must be >= gate_quantile");
}

double log_gamma(double x) {
  int sign = 0;
  return ::lgamma_r(x, &sign);
}

namespace {

// series expansion, converges fast for x < a + 1
double gamma_p_series(double a, double x) {
  double term = 1.0 / a, sum = term;
  for (int n = 1; n < 500; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * 1e-16) break;
  }
  return sum * std::exp(-x + a * std::log(x) - log_gamma(a));
}

// continued fraction (modified Lentz) for the upper function Q, for x >= a + 1
double gamma_q_fraction(double a, double x) {
  constexpr double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 500; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return std::exp(-x + a * std::log(x) - log_gamma(a)) * h;
}

// standard normal quantile (Abramowitz and Stegun 26.2.23, |error| < 4.5e-4): a starting point only
double normal_quantile_rough(double p) {
  const double q = p < 0.5 ? p : 1.0 - p;
  const double t = std::sqrt(-2.0 * std::log(q));
  const double z = t - (2.515517 + 0.802853 * t + 0.010328 * t * t) /
                           (1.0 + 1.432788 * t + 0.189269 * t * t + 0.001308 * t * t * t);
  return p < 0.5 ? -z : z;
}

}  // namespace

double regularized_gamma_p(double a, double x) {
  assert(a > 0.0);
  if (x <= 0.0) return 0.0;
  if (x < a + 1.0) return gamma_p_series(a, x);
  return 1.0 - gamma_q_fraction(a, x);
}

double chi2_cdf(double x, int dof) { return regularized_gamma_p(0.5 * dof, 0.5 * x); }

double chi2_quantile(double p, int dof) {
  assert(p > 0.0 && p < 1.0 && dof >= 1);
  const double k = dof;
  // Wilson-Hilferty start, then Newton steps on the cdf
  const double z = normal_quantile_rough(p);
  const double w = 1.0 - 2.0 / (9.0 * k) + z * std::sqrt(2.0 / (9.0 * k));
  double x = std::max(k * w * w * w, 1e-3);
  for (int it = 0; it < 100; ++it) {
    const double f = chi2_cdf(x, dof) - p;
    const double log_pdf = (0.5 * k - 1.0) * std::log(x) - 0.5 * x - 0.5 * k * std::log(2.0) - log_gamma(0.5 * k);
    double step = f / std::exp(log_pdf);
    // keep x positive: a step past zero becomes a halving
    if (x - step <= 0.0) step = 0.5 * x;
    x -= step;
    if (std::abs(step) < 1e-12 * std::max(1.0, x)) break;
  }
  return x;
}

namespace {

// pairs (key, tie, observation, landmark) taken greedily in ascending order, each observation and
// each landmark at most once; ties fall to the index, so the result never depends on the sort
std::vector<int> take_greedily(std::vector<std::tuple<double, double, int, int>>& pairs, int rows, int cols) {
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> result(rows, -1);
  std::vector<char> used(cols, 0);
  for (const auto& [key, tie, i, j] : pairs) {
    if (result[i] >= 0 || used[j]) continue;
    result[i] = j;
    used[j] = 1;
  }
  return result;
}

}  // namespace

std::vector<int> associate_nearest_neighbour(const Eigen::MatrixXd& d2, double gate) {
  std::vector<std::tuple<double, double, int, int>> pairs;
  for (int i = 0; i < d2.rows(); ++i)
    for (int j = 0; j < d2.cols(); ++j)
      if (d2(i, j) < gate) pairs.emplace_back(d2(i, j), 0.0, i, j);
  return take_greedily(pairs, static_cast<int>(d2.rows()), static_cast<int>(d2.cols()));
}

std::vector<int> associate_appearance(const Eigen::MatrixXd& d2, const Eigen::MatrixXd& dd, double gate,
                                      double threshold, bool by_descriptor) {
  assert(d2.rows() == dd.rows() && d2.cols() == dd.cols());
  std::vector<std::tuple<double, double, int, int>> pairs;
  for (int i = 0; i < d2.rows(); ++i)
    for (int j = 0; j < d2.cols(); ++j)
      if (d2(i, j) < gate && dd(i, j) < threshold)
        pairs.emplace_back(by_descriptor ? dd(i, j) : d2(i, j), by_descriptor ? d2(i, j) : dd(i, j), i, j);
  return take_greedily(pairs, static_cast<int>(d2.rows()), static_cast<int>(d2.cols()));
}

namespace {

struct JcbbSearch {
  const Eigen::MatrixXd& d2;
  double individual_gate;
  double quantile;
  int measurement_dim;
  const JointDistance& joint_d2;
  int max_nodes;

  std::vector<std::vector<int>> candidates;  // per observation, ascending distance
  std::vector<double> joint_gate;            // by pairing count
  std::vector<int> hypothesis, best;
  std::vector<char> used;
  int best_pairs = 0;
  double best_distance = std::numeric_limits<double>::infinity();
  int nodes = 0;

  void run(int i, int pairs, double distance) {
    const int n = static_cast<int>(hypothesis.size());
    if (i == n) {
      if (pairs > best_pairs || (pairs == best_pairs && pairs > 0 && distance < best_distance)) {
        best = hypothesis;
        best_pairs = pairs;
        best_distance = distance;
      }
      return;
    }
    if (++nodes > max_nodes) return;
    for (int j : candidates[i]) {
      if (used[j]) continue;
      hypothesis[i] = j;
      const double jd = joint_d2(hypothesis);
      if (jd < joint_gate[pairs + 1]) {
        used[j] = 1;
        run(i + 1, pairs + 1, jd);
        used[j] = 0;
      }
      hypothesis[i] = -1;
    }
    // leaving observation i unpaired can only win if the rest can still beat the best
    if (pairs + (n - i - 1) >= best_pairs) run(i + 1, pairs, distance);
  }
};

}  // namespace

std::vector<int> associate_jcbb(const Eigen::MatrixXd& d2, double individual_gate, double quantile,
                                int measurement_dim, const JointDistance& joint_d2, int max_nodes) {
  const int n = static_cast<int>(d2.rows());
  JcbbSearch s{d2, individual_gate, quantile, measurement_dim, joint_d2, max_nodes, {}, {}, {}, {}, {}, 0,
               std::numeric_limits<double>::infinity(), 0};
  s.candidates.resize(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < d2.cols(); ++j)
      if (d2(i, j) < individual_gate) s.candidates[i].push_back(j);
    std::sort(s.candidates[i].begin(), s.candidates[i].end(),
              [&](int a, int b) { return d2(i, a) < d2(i, b) || (d2(i, a) == d2(i, b) && a < b); });
  }
  s.joint_gate.assign(n + 1, 0.0);
  for (int p = 1; p <= n; ++p) s.joint_gate[p] = chi2_quantile(quantile, measurement_dim * p);
  s.hypothesis.assign(n, -1);
  s.best.assign(n, -1);
  s.used.assign(d2.cols(), 0);
  s.run(0, 0, 0.0);
  return s.best;
}

}  // namespace explora

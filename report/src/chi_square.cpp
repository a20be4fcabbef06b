#include "explora/report/chi_square.h"

#include <cassert>
#include <cmath>
#include <limits>

namespace explora::report {

namespace {

// regularised lower incomplete gamma P(a, x): the series below a + 1, else the continued
// fraction of Q = 1 - P (modified Lentz), both to double precision
double lower_gamma_regularised(double a, double x) {
  if (x <= 0) return 0.0;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 10000 && std::fabs(term) > 1e-17 * std::fabs(sum); ++n) {
      term *= x / (a + n);
      sum += term;
    }
    return std::min(1.0, sum * std::exp(log_prefix));
  }
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, f = d;
  for (int n = 1; n < 10000; ++n) {
    const double an = -n * (n - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    f *= delta;
    if (std::fabs(delta - 1.0) < 1e-16) break;
  }
  return std::max(0.0, 1.0 - std::exp(log_prefix) * f);
}

}  // namespace

double chi_square_cdf(double x, double dof) {
  assert(dof > 0);
  return lower_gamma_regularised(dof / 2.0, x / 2.0);
}

double chi_square_quantile(double p, double dof) {
  assert(p > 0 && p < 1 && dof > 0);
  double lo = 0.0, hi = dof + 1.0;
  while (chi_square_cdf(hi, dof) < p) hi *= 2.0;
  // bisection: the cdf is monotone, 200 halvings reach the double resolution of any bracket
  for (int i = 0; i < 200 && hi - lo > 1e-14 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chi_square_cdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Interval nees_band(int count) {
  if (count < 1) return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  const double k = count, dof = kPoseDof * k;
  return {chi_square_quantile(0.025, dof) / k, chi_square_quantile(0.975, dof) / k};
}

}  // namespace explora::report

// The chi-square distribution: the gates of data association, the NEES and NIS bounds of the
// metrics, the Monte-Carlo consistency band and the report's bands all use these.
#pragma once

namespace explora {

/// log |Gamma(x)|, safe on any thread: std::lgamma writes the global signgam (POSIX), a data race
/// between a campaign's trials that compute their gates at once.
double log_gamma(double x);
/// Lower regularised gamma function P(a, x).
double regularized_gamma_p(double a, double x);
/// Chi-square cumulative distribution with dof degrees of freedom.
double chi2_cdf(double x, int dof);
/// The p-quantile of the chi-square distribution (0 < p < 1, dof >= 1).
double chi2_quantile(double p, int dof);

}  // namespace explora

// The chi-square quantiles the report's bands use (the engine's, explora/chi_square.h) against
// printed tables, and the band of a mean of NEES values.
#include "explora/report/chi_square.h"

#include <gtest/gtest.h>

#include <cmath>

namespace explora::report {
namespace {

TEST(ChiSquare, QuantilesMatchPrintedTablesAndInvertTheCdf) {
  // Abramowitz and Stegun table 26.8 / NIST handbook 1.3.6.7.4
  EXPECT_NEAR(chi2_quantile(0.025, 3), 0.215795, 1e-6);
  EXPECT_NEAR(chi2_quantile(0.975, 3), 9.348404, 1e-6);
  EXPECT_NEAR(chi2_quantile(0.025, 30), 16.791, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.975, 30), 46.979, 1e-3);
  for (int dof : {1, 2, 3, 6, 15, 30, 150, 600, 3000})
    for (double p : {0.001, 0.025, 0.5, 0.95, 0.975, 0.999})
      EXPECT_NEAR(chi2_cdf(chi2_quantile(p, dof), dof), p, 1e-9) << "dof " << dof << " p " << p;
}

TEST(ChiSquare, NeesBandOfOneValueIsThePerStepBoundAndNarrowsAroundThree) {
  const Interval one = nees_band(1);
  EXPECT_NEAR(one.low, 0.215795, 1e-6);
  EXPECT_NEAR(one.high, 9.348404, 1e-6);
  // the mean of K values: chi2_3K / K, which tends to 1 +- 1.96 sqrt(2 / (3K)) times 3
  const Interval many = nees_band(600);
  EXPECT_NEAR(many.low, 3 * (1 - 1.96 * std::sqrt(2.0 / 1800)), 0.01);
  EXPECT_NEAR(many.high, 3 * (1 + 1.96 * std::sqrt(2.0 / 1800)), 0.01);
  double width = INFINITY;
  for (int k : {1, 2, 5, 10, 50, 200}) {
    const Interval b = nees_band(k);
    EXPECT_LT(b.low, 3.0);
    EXPECT_GT(b.high, 3.0);
    EXPECT_LT(b.high - b.low, width) << k;
    width = b.high - b.low;
  }
  EXPECT_TRUE(std::isnan(nees_band(0).low));
}

}  // namespace
}  // namespace explora::report

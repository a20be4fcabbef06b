#include "explora/report/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace explora::report {
namespace {

TEST(Statistics, StudentTQuantileMatchesTables) {
  // two-sided 95% critical values from any t table
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.706205, 1e-5);
  EXPECT_NEAR(student_t_quantile(0.975, 2), 4.302653, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 4), 2.776445, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 7), 2.364624, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 30), 2.042272, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.025, 4), -2.776445, 1e-6);
  // with many degrees of freedom t tends to the normal 1.959964
  EXPECT_NEAR(student_t_quantile(0.975, 1e6), 1.959964, 1e-5);
  EXPECT_NEAR(student_t_cdf(student_t_quantile(0.9, 3), 3), 0.9, 1e-12);
}

TEST(Statistics, IncompleteBetaClosedForms) {
  for (double x : {0.1, 0.5, 0.77}) {
    EXPECT_NEAR(incomplete_beta(1, 1, x), x, 1e-13);
    EXPECT_NEAR(incomplete_beta(3, 1, x), x * x * x, 1e-13);
    EXPECT_NEAR(incomplete_beta(1, 2, x), 1 - (1 - x) * (1 - x), 1e-13);
  }
  EXPECT_NEAR(normal_cdf(1.959963984540054), 0.975, 1e-12);
}

TEST(Statistics, SummaryOfKnownSample) {
  const Summary s = summarize({2, 4, 4, 4, 5, 5, 7, 9, NAN});  // the NaN is an absent value
  EXPECT_EQ(s.n, 8);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_DOUBLE_EQ(s.median, 4.5);
  EXPECT_NEAR(s.std, std::sqrt(32.0 / 7.0), 1e-12);
  const double half = 2.364624 * std::sqrt(32.0 / 7.0) / std::sqrt(8.0);
  EXPECT_NEAR(s.ci_low, 5 - half, 1e-5);
  EXPECT_NEAR(s.ci_high, 5 + half, 1e-5);
  EXPECT_EQ(s.min, 2);
  EXPECT_EQ(s.max, 9);
  const Summary one = summarize({3});
  EXPECT_EQ(one.mean, 3);
  EXPECT_TRUE(std::isnan(one.std));
  EXPECT_TRUE(std::isnan(one.ci_low));
  const Summary two = summarize({3, 5});
  EXPECT_NEAR(two.std, std::sqrt(2.0), 1e-12);
  EXPECT_TRUE(std::isnan(two.ci_low) && std::isnan(two.ci_high));  // t(0.975, 1) = 12.7: no interval
  const Summary none = summarize({NAN});
  EXPECT_EQ(none.n, 0);
  EXPECT_TRUE(std::isnan(none.mean));  // absent, never zero
}

// a non-negative quantity's interval stops at zero, a fraction's at one; the mean stays inside
TEST(Statistics, IntervalIsCutToTheRange) {
  const std::vector<double> times{1, 2, 100};
  const Summary whole = summarize(times);
  ASSERT_LT(whole.ci_low, 0.0);
  const Summary cut = summarize(times, Range{0.0, INFINITY});
  EXPECT_EQ(cut.ci_low, 0.0);
  EXPECT_DOUBLE_EQ(cut.ci_high, whole.ci_high);
  EXPECT_DOUBLE_EQ(cut.mean, whole.mean);
  const Summary fraction = summarize({0.9, 0.99, 1.0}, Range{0.0, 1.0});
  EXPECT_EQ(fraction.ci_high, 1.0);
  EXPECT_GT(fraction.ci_low, 0.0);
  EXPECT_LE(fraction.ci_low, fraction.mean);
}

TEST(Statistics, WilsonIntervalOfZeroOutOfTen) {
  const Interval w = wilson_interval(0, 10);
  EXPECT_DOUBLE_EQ(w.low, 0.0);
  EXPECT_NEAR(w.high, 0.27753, 1e-5);
  const Interval half = wilson_interval(5, 10);
  EXPECT_NEAR(half.low + half.high, 1.0, 1e-12);  // symmetric around one half
}

TEST(Statistics, MannWhitneyExactWithoutTies) {
  // complete separation of 3 vs 3: one arrangement in C(6, 3) = 20 on each side
  MannWhitney r = mann_whitney_u({1, 2, 3}, {4, 5, 6});
  EXPECT_TRUE(r.exact);
  EXPECT_EQ(r.u, 0);
  EXPECT_NEAR(r.p, 2.0 / 20.0, 1e-12);
  r = mann_whitney_u({6, 7, 8, 9, 10}, {1, 2, 3, 4, 5});
  EXPECT_EQ(r.u, 25);
  EXPECT_NEAR(r.p, 2.0 / 252.0, 1e-12);  // C(10, 5) = 252
  // U = 1 of 2 vs 2 (one inversion): P(U <= 1) = 2/6
  r = mann_whitney_u({1, 3}, {2, 4});
  EXPECT_EQ(r.u, 1);
  EXPECT_NEAR(r.p, 2.0 * 2.0 / 6.0, 1e-12);
}

TEST(Statistics, MannWhitneyNormalWithTieCorrection) {
  // ranks by hand: 1 | 2 2 2 -> 3 | 3 3 -> 5.5 | 4 4 -> 7.5; R_a = 1 + 3 + 3 + 5.5
  const MannWhitney r = mann_whitney_u({1, 2, 2, 3}, {2, 3, 4, 4});
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.u, 12.5 - 10.0);
  const double variance = 16.0 / 12.0 * (9.0 - 36.0 / 56.0);  // ties 3, 2, 2: sum t^3 - t = 36
  const double z = (std::fabs(2.5 - 8.0) - 0.5) / std::sqrt(variance);
  EXPECT_NEAR(r.z, -z, 1e-12);
  EXPECT_NEAR(r.p, std::erfc(z / std::sqrt(2.0)), 1e-12);
  // all values tied: no evidence
  EXPECT_EQ(mann_whitney_u({1, 1}, {1, 1, 1}).p, 1.0);
  EXPECT_EQ(mann_whitney_u({}, {1, 2}).p, 1.0);
}

TEST(Statistics, MannWhitneyExactAgreesWithNormalForLargerSamples) {
  // 20 even values against 20 odd ones: no ties, so the exact distribution applies
  std::vector<double> a, b;
  for (int i = 0; i < 20; ++i) a.push_back(2 * i + (i % 3 == 0 ? 6 : 0)), b.push_back(2 * i + 3);
  const MannWhitney exact = mann_whitney_u(a, b);
  ASSERT_TRUE(exact.exact);
  const MannWhitney swapped = mann_whitney_u(b, a);
  EXPECT_NEAR(exact.p, swapped.p, 1e-12);
  EXPECT_DOUBLE_EQ(exact.u + swapped.u, 400.0);
  // the normal approximation is close at 20 a side
  const double variance = 20.0 * 20.0 * 41.0 / 12.0;
  const double z = (std::fabs(exact.u - 200.0) - 0.5) / std::sqrt(variance);
  EXPECT_NEAR(exact.p, std::erfc(z / std::sqrt(2.0)), 0.01);
}

TEST(Statistics, HolmStepDown) {
  const std::vector<double> adjusted = holm_adjust({0.01, 0.04, 0.03, 0.005});
  // sorted 0.005*4 = 0.02, 0.01*3 = 0.03, 0.03*2 = 0.06, 0.04*1 -> kept monotone at 0.06
  ASSERT_EQ(adjusted.size(), 4u);
  EXPECT_NEAR(adjusted[0], 0.03, 1e-15);
  EXPECT_NEAR(adjusted[1], 0.06, 1e-15);
  EXPECT_NEAR(adjusted[2], 0.06, 1e-15);
  EXPECT_NEAR(adjusted[3], 0.02, 1e-15);
  EXPECT_EQ(holm_adjust({0.6, 0.7})[1], 1.0);  // capped at 1
}

TEST(Statistics, BootstrapIntervalIsReproducibleAndCoversTheDifference) {
  std::vector<double> a, b;
  for (int i = 0; i < 100; ++i) a.push_back(i + 10.0), b.push_back(i);
  const Interval x = bootstrap_mean_difference(a, b);
  const Interval y = bootstrap_mean_difference(a, b);
  EXPECT_EQ(x.low, y.low);
  EXPECT_EQ(x.high, y.high);
  EXPECT_LT(x.low, 10.0);
  EXPECT_GT(x.high, 10.0);
  // width about 2 * 1.96 standard errors: se = sqrt(2 * var / 100), var of 0..99 = (100^2 - 1) / 12
  const double width = 2 * 1.959964 * std::sqrt(2 * (100.0 * 100.0 - 1) / 12.0 / 100.0);
  EXPECT_NEAR(x.high - x.low, width, 0.15 * width);
  const Interval other_seed = bootstrap_mean_difference(a, b, 0.95, 2000, 7);
  EXPECT_NE(other_seed.low, x.low);
  const Interval constant = bootstrap_mean_difference({3, 3, 3}, {1, 1});
  EXPECT_EQ(constant.low, 2.0);
  EXPECT_EQ(constant.high, 2.0);
  EXPECT_TRUE(std::isnan(bootstrap_mean_difference({}, {1}).low));
}

}  // namespace
}  // namespace explora::report

#include "explora/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

namespace explora {
namespace {

TEST(Rng, SameSeedSameSequenceOtherSeedOther) {
  Rng a(42), b(42), c(43);
  int same_c = 0;
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    same_c += x == c.next_u64();
  }
  EXPECT_EQ(same_c, 0);
}

TEST(Rng, StreamsDifferByKindAndRobotAndAreReproducible) {
  std::vector<std::uint64_t> firsts;
  for (int kind = 1; kind <= 8; ++kind)
    for (int robot = 0; robot < 5; ++robot)
      firsts.push_back(Rng::stream(7, static_cast<StreamKind>(kind), robot).next_u64());
  for (std::size_t i = 0; i < firsts.size(); ++i)
    for (std::size_t j = i + 1; j < firsts.size(); ++j) EXPECT_NE(firsts[i], firsts[j]);
  EXPECT_EQ(Rng::stream(7, StreamKind::kLaser, 2).next_u64(), Rng::stream(7, StreamKind::kLaser, 2).next_u64());
  EXPECT_NE(Rng::stream(7, StreamKind::kLaser, 2).next_u64(), Rng::stream(8, StreamKind::kLaser, 2).next_u64());
}

TEST(Rng, UniformMomentsMatchTheUnitInterval) {
  Rng rng(1);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  // standard error of the mean: sqrt(1/12/n) = 6.5e-4; 5 of them
  EXPECT_NEAR(mean, 0.5, 3.3e-3);
  EXPECT_NEAR(var, 1.0 / 12.0, 1.5e-3);
}

TEST(Rng, UniformIndexIsUnbiasedAndInRange) {
  Rng rng(2);
  const int n = 7, draws = 140000;
  std::vector<int> count(n, 0);
  for (int i = 0; i < draws; ++i) {
    const std::uint64_t k = rng.uniform_index(n);
    ASSERT_LT(k, static_cast<std::uint64_t>(n));
    ++count[k];
  }
  // chi-square with 6 degrees of freedom: 22.5 is its 99.9th percentile
  double chi2 = 0;
  const double expected = static_cast<double>(draws) / n;
  for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
  EXPECT_LT(chi2, 22.5);
  // a bound just above 2^63 makes modulo bias obvious if rejection were missing
  const std::uint64_t big = (1ULL << 63) + (1ULL << 62);
  int below_half = 0;
  for (int i = 0; i < 20000; ++i) below_half += rng.uniform_index(big) < big / 2;
  // unbiased: p = 0.5, sd 0.0035; the modulo-biased draw gives p = 0.625
  EXPECT_NEAR(below_half / 20000.0, 0.5, 0.02);
}

TEST(Rng, NormalHasUnitMomentsAndGaussianKurtosis) {
  Rng rng(3);
  const int n = 200000;
  double s1 = 0, s2 = 0, s4 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = rng.normal();
    s1 += z;
    s2 += z * z;
    s4 += z * z * z * z;
  }
  EXPECT_NEAR(s1 / n, 0.0, 0.012);     // 5 standard errors
  EXPECT_NEAR(s2 / n, 1.0, 0.016);     // sd of z^2 is sqrt(2)
  EXPECT_NEAR(s4 / n, 3.0, 0.11);      // sd of z^4 is sqrt(96)
}

TEST(Rng, TruncatedNormalStaysInsideAndHasTheTruncatedVariance) {
  Rng rng(4);
  const int n = 100000;
  double s1 = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.truncated_normal(2.0, 0.5, 1.0);
    ASSERT_LE(std::abs(x - 2.0), 0.5 + 1e-12);
    s1 += x - 2.0;
    s2 += (x - 2.0) * (x - 2.0);
  }
  // the unit normal truncated at +-1 has variance 1 - 2 phi(1) / (2 Phi(1) - 1) = 0.2911
  EXPECT_NEAR(s1 / n, 0.0, 0.005);
  EXPECT_NEAR(s2 / n / 0.25, 0.2911, 0.005);
}

TEST(Rng, Fnv1aMatchesPublishedVectors) {
  EXPECT_EQ(fnv1a64("", 0), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a", 1), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar", 6), 0x85944171f73967e8ULL);
  // chaining equals hashing the concatenation
  EXPECT_EQ(fnv1a64("bar", 3, fnv1a64("foo", 3)), fnv1a64("foobar", 6));
}

}  // namespace
}  // namespace explora

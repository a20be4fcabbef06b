// Log-space weights and low-variance resampling: the statistics that make systematic
// resampling correct (each particle drawn floor(M w) or ceil(M w) times, and M w on average).
#include "slam/resampling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace explora {
namespace {

TEST(Resampling, NormalisationIsShiftInvariantAndSumsToOne) {
  std::vector<double> a = {-1000.0, -1001.0, -1003.5}, b = {2.0, 1.0, -1.5}, wa, wb;
  ASSERT_TRUE(normalize_log_weights(a, wa));
  ASSERT_TRUE(normalize_log_weights(b, wb));
  EXPECT_EQ(a[0], 0.0);
  const double z = 1.0 + std::exp(-1.0) + std::exp(-3.5);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(wa[i], wb[i], 1e-15);
  EXPECT_NEAR(wa[1], std::exp(-1.0) / z, 1e-15);
  EXPECT_NEAR(std::accumulate(wa.begin(), wa.end(), 0.0), 1.0, 1e-15);
  std::vector<double> bad = {-INFINITY, NAN}, wbad;
  EXPECT_FALSE(normalize_log_weights(bad, wbad));
}

TEST(Resampling, EffectiveSampleSize) {
  EXPECT_NEAR(effective_sample_size(std::vector<double>(40, 1.0 / 40)), 40.0, 1e-9);
  std::vector<double> one(40, 0.0);
  one[7] = 1.0;
  EXPECT_DOUBLE_EQ(effective_sample_size(one), 1.0);
  // two equal halves: 2
  std::vector<double> two(10, 0.0);
  two[1] = two[8] = 0.5;
  EXPECT_DOUBLE_EQ(effective_sample_size(two), 2.0);
}

TEST(Resampling, CountsAreFloorOrCeilAndUnbiased) {
  constexpr int kM = 25, kTrials = 20000;
  Rng rng(5);
  std::vector<double> w(kM);
  double sum = 0;
  for (double& x : w) sum += (x = rng.uniform() * rng.uniform());
  for (double& x : w) x /= sum;
  std::vector<double> mean_count(kM, 0.0);
  std::vector<int> parents;
  for (int t = 0; t < kTrials; ++t) {
    low_variance_resample(w, rng, parents);
    ASSERT_EQ(parents.size(), static_cast<std::size_t>(kM));
    ASSERT_TRUE(std::is_sorted(parents.begin(), parents.end()));
    std::vector<int> count(kM, 0);
    for (int p : parents) ++count[p];
    for (int i = 0; i < kM; ++i) {
      // the defining property of systematic resampling (one draw spread evenly)
      ASSERT_GE(count[i], std::floor(kM * w[i]) - 1e-9) << i;
      ASSERT_LE(count[i], std::ceil(kM * w[i]) + 1e-9) << i;
      mean_count[i] += count[i] / static_cast<double>(kTrials);
    }
  }
  // a count takes two adjacent values, so its variance is at most 1/4 and the mean of 20000 has
  // a standard deviation of at most 0.0035; 6 of them
  for (int i = 0; i < kM; ++i) EXPECT_NEAR(mean_count[i], kM * w[i], 0.021) << i;
}

TEST(Resampling, DegenerateWeightsGiveOneParent) {
  std::vector<double> w(10, 0.0);
  w[9] = 1.0;
  Rng rng(1);
  std::vector<int> parents;
  low_variance_resample(w, rng, parents);
  for (int p : parents) EXPECT_EQ(p, 9);
}

}  // namespace
}  // namespace explora

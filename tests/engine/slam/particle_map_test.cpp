// The copy-on-write particle map: copies share blocks, a write clones only the block it touches,
// and no sequence of copies and writes ever shows one map's change in another (checked against
// deep copies); the block bounds the association search relies on stay exact.
#include "slam/particle_map.h"

#include <gtest/gtest.h>

#include <vector>

#include "explora/rng.h"

namespace explora {
namespace {

using Map3 = ParticleMap<3>;

MapLandmark<3> landmark(double x, double y, double z, double var, int id) {
  MapLandmark<3> l;
  l.mean << x, y, z;
  l.covariance = var * Eigen::Matrix3d::Identity();
  l.true_id = id;
  return l;
}

TEST(ParticleMap, CopySharesBlocksAndWriteClonesOnlyOne) {
  Map3 a;
  for (int i = 0; i < 3 * Map3::kBlock + 2; ++i) a.push_back(landmark(i, 0, 0, 0.1, i));
  ASSERT_EQ(a.blocks(), 4);
  Map3 b = a;
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(a.shares_block(b, k));
  const int i = Map3::kBlock + 3;  // in block 1
  b.set(i, Eigen::Vector3d(-5, 1, 2), 0.5 * Eigen::Matrix3d::Identity());
  EXPECT_TRUE(a.shares_block(b, 0));
  EXPECT_FALSE(a.shares_block(b, 1));
  EXPECT_TRUE(a.shares_block(b, 2));
  EXPECT_TRUE(a.shares_block(b, 3));
  EXPECT_EQ(a[i].mean, Eigen::Vector3d(i, 0, 0));
  EXPECT_EQ(b[i].mean, Eigen::Vector3d(-5, 1, 2));
  EXPECT_EQ(b[i].true_id, i);  // set keeps the identity
  // appending to a shared, partly filled last block clones it
  b.push_back(landmark(9, 9, 9, 0.1, 99));
  EXPECT_EQ(a.size(), 3 * Map3::kBlock + 2);
  EXPECT_EQ(b.size(), 3 * Map3::kBlock + 3);
  EXPECT_FALSE(a.shares_block(b, 3));
  // a second write to an unshared block works in place
  const void* before = b.block_identity(1);
  b.set(i, Eigen::Vector3d(-6, 1, 2), 0.5 * Eigen::Matrix3d::Identity());
  EXPECT_EQ(b.block_identity(1), before);
}

TEST(ParticleMap, BlockBoundsAreTheBoxAndLargestTrace) {
  Map3 m;
  Rng rng(3);
  for (int i = 0; i < 40; ++i) m.push_back(landmark(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(0, 2), rng.uniform(0.01, 1), i));
  for (int k = 0; k < 10; ++k)
    m.set(static_cast<int>(rng.uniform_index(40)), Eigen::Vector3d(rng.uniform(-9, 9), 0, 0),
          rng.uniform(0.01, 2) * Eigen::Matrix3d::Identity());
  for (int b = 0; b < m.blocks(); ++b) {
    const Map3::Block& blk = m.block(b);
    Eigen::Vector3d lo = blk.items[0].mean, hi = lo;
    double tr = 0;
    for (int k = 0; k < blk.size; ++k) {
      lo = lo.cwiseMin(blk.items[k].mean);
      hi = hi.cwiseMax(blk.items[k].mean);
      tr = std::max(tr, blk.items[k].covariance.trace());
    }
    EXPECT_EQ(blk.lo, lo);
    EXPECT_EQ(blk.hi, hi);
    EXPECT_EQ(blk.max_trace, tr);
  }
}

// what a particle filter does to its maps: copy from others (resampling), write, append; every
// map must read exactly like its deep-copied reference after every operation
TEST(ParticleMap, RandomCopiesAndWritesNeverAlias) {
  constexpr int kMaps = 12;
  std::vector<Map3> maps(kMaps);
  std::vector<std::vector<MapLandmark<3>>> truth(kMaps);
  Rng rng(11);
  int next_id = 0;
  for (int op = 0; op < 4000; ++op) {
    const int a = static_cast<int>(rng.uniform_index(kMaps));
    const double u = rng.uniform();
    if (u < 0.1) {
      const int src = static_cast<int>(rng.uniform_index(kMaps));
      maps[a] = maps[src];
      truth[a] = truth[src];
    } else if (u < 0.4 || truth[a].empty()) {
      const auto l = landmark(rng.uniform(-5, 5), rng.uniform(-5, 5), 1, 0.2, next_id++);
      maps[a].push_back(l);
      truth[a].push_back(l);
    } else {
      const int i = static_cast<int>(rng.uniform_index(truth[a].size()));
      const Eigen::Vector3d mean(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(0, 2));
      const Eigen::Matrix3d cov = rng.uniform(0.01, 1) * Eigen::Matrix3d::Identity();
      maps[a].set(i, mean, cov);
      truth[a][i].mean = mean;
      truth[a][i].covariance = cov;
    }
    if (op % 50 == 0 || op == 3999) {
      for (int k = 0; k < kMaps; ++k) {
        ASSERT_EQ(maps[k].size(), static_cast<int>(truth[k].size()));
        for (int i = 0; i < maps[k].size(); ++i) {
          ASSERT_EQ(maps[k][i].mean, truth[k][i].mean) << "map " << k << " landmark " << i << " op " << op;
          ASSERT_EQ(maps[k][i].covariance, truth[k][i].covariance);
          ASSERT_EQ(maps[k][i].true_id, truth[k][i].true_id);
        }
      }
    }
  }
}

}  // namespace
}  // namespace explora

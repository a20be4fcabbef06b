// The localisation state of the integrated behaviours: dispersion, two-threshold hysteresis (and
// the hybrid's thresholds that grow when they stop it exploring) and the precise-pose map
// (reference 2.7).
#include "planners/hysteresis.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "explora/geometry.h"

namespace explora {
namespace {

TEST(PoseDispersion, IsTheAreaOfTheThreeSigmaEllipse) {
  Eigen::Matrix3d p = Eigen::Vector3d(0.04 * 0.04, 0.01 * 0.01, 0.5).asDiagonal();
  EXPECT_NEAR(pose_dispersion(p), kPi * (3 * 0.04) * (3 * 0.01), 1e-12);
  // the same ellipse turned by 30 degrees has the same area; theta terms do not count
  const Eigen::Matrix2d rot = Eigen::Rotation2Dd(kPi / 6).toRotationMatrix();
  Eigen::Matrix3d q = p;
  q.topLeftCorner<2, 2>() = rot * p.topLeftCorner<2, 2>() * rot.transpose();
  q(0, 2) = q(2, 0) = 0.01;
  EXPECT_NEAR(pose_dispersion(q), pose_dispersion(p), 1e-12);
  EXPECT_EQ(pose_dispersion(Eigen::Matrix3d::Zero()), 0.0);
  // a slightly negative eigenvalue (round-off) counts as 0, not NaN
  Eigen::Matrix3d bad = Eigen::Vector3d(0.01, -1e-18, 0).asDiagonal();
  EXPECT_EQ(pose_dispersion(bad), 0.0);
}

TEST(LocalisationHysteresis, SwitchesOnlyPastTheOuterThresholds) {
  LocalisationHysteresis h(0.02, 0.06);
  EXPECT_FALSE(h.badly_localised());
  EXPECT_FALSE(h.update(0.05));  // between: stays well localised
  EXPECT_FALSE(h.badly_localised());
  EXPECT_TRUE(h.update(0.07));
  EXPECT_TRUE(h.badly_localised());
  EXPECT_FALSE(h.update(0.03));  // between: stays badly localised
  EXPECT_TRUE(h.badly_localised());
  EXPECT_FALSE(h.update(0.06));  // the threshold itself is not past it
  EXPECT_TRUE(h.update(0.019));
  EXPECT_FALSE(h.badly_localised());
}

TEST(AdaptiveLocalisation, RaisesBothThresholdsAfterAnExcursionThatTaughtTheGridNothing) {
  using Change = AdaptiveLocalisation::Change;
  AdaptiveLocalisation a(0.02, 0.06, 2.0, 100);
  EXPECT_EQ(a.update(0.01, 1000), Change::kNone);  // the first excursion starts at 1000 known cells
  // it learnt 150 cells before crossing the high threshold: progress, so an ordinary return
  EXPECT_EQ(a.update(0.07, 1150), Change::kBadly);
  EXPECT_EQ(a.last_excursion_gain(), 150);
  EXPECT_TRUE(a.badly_localised());
  EXPECT_EQ(a.update(0.03, 1200), Change::kNone);
  EXPECT_EQ(a.update(0.01, 1210), Change::kWell);  // the next excursion starts at 1210
  // 99 cells: no progress; the thresholds double and the excursion goes on, well localised
  EXPECT_EQ(a.update(0.065, 1309), Change::kRaised);
  EXPECT_EQ(a.last_excursion_gain(), 99);
  EXPECT_FALSE(a.badly_localised());
  EXPECT_DOUBLE_EQ(a.scale(), 2.0);
  EXPECT_DOUBLE_EQ(a.low(), 0.04);
  EXPECT_DOUBLE_EQ(a.high(), 0.12);
  EXPECT_EQ(a.update(0.11, 1309), Change::kNone);  // under the raised threshold
  // a jump far past it raises as often as it takes to get under it: 0.12 -> 0.24 -> 0.48
  EXPECT_EQ(a.update(0.3, 1350), Change::kRaised);
  EXPECT_DOUBLE_EQ(a.scale(), 8.0);
  EXPECT_DOUBLE_EQ(a.high(), 0.48);
  EXPECT_FALSE(a.badly_localised());
  // with progress since the last raise it returns, at the raised thresholds
  EXPECT_EQ(a.update(0.5, 1450), Change::kBadly);
  EXPECT_EQ(a.update(0.2, 1450), Change::kNone);  // above the raised low threshold (0.16)
  EXPECT_EQ(a.update(0.15, 1450), Change::kWell);
}

TEST(AdaptiveLocalisation, GrowthOneIsTheReferenceHysteresis) {
  using Change = AdaptiveLocalisation::Change;
  AdaptiveLocalisation a(0.02, 0.06, 1.0, 100);
  EXPECT_EQ(a.update(0.01, 0), Change::kNone);
  EXPECT_EQ(a.update(0.07, 0), Change::kBadly);  // nothing learnt, yet no raise
  EXPECT_DOUBLE_EQ(a.scale(), 1.0);
  EXPECT_DOUBLE_EQ(a.high(), 0.06);
  EXPECT_EQ(a.update(0.019, 0), Change::kWell);
}

TEST(PrecisePoseMap, MarksUnmarksAndClears) {
  GridGeometry g;
  g.width = 20;
  g.height = 20;
  PrecisePoseMap map;
  map.reset(g);
  for (int x = 2; x < 15; ++x) map.update(g.index(x, 10), 0.01, 0.02, 0.06, 7);
  EXPECT_EQ(map.count(), 13);
  map.update(g.index(2, 10), 0.04, 0.02, 0.06, 7);  // between the thresholds: this cell only
  EXPECT_FALSE(map.precise(g.index(2, 10)));
  EXPECT_EQ(map.count(), 12);
  map.update(g.index(8, 10), 0.1, 0.02, 0.06, 7);  // badly localised: x 5..11 cleared
  EXPECT_EQ(map.count(), 12 - 7);
  EXPECT_TRUE(map.precise(g.index(4, 10)));
  EXPECT_FALSE(map.precise(g.index(5, 10)));
  EXPECT_FALSE(map.precise(g.index(11, 10)));
  EXPECT_TRUE(map.precise(g.index(12, 10)));
  std::vector<int> cells;
  map.cells_in(0, 0, 4, 19, cells);
  EXPECT_EQ(cells, (std::vector<int>{g.index(3, 10), g.index(4, 10)}));
}

}  // namespace
}  // namespace explora

#include "explora/appearance.h"

#include <gtest/gtest.h>

#include <set>

#include "explora/scenario.h"

namespace explora {
namespace {

std::vector<Landmark> some_landmarks(int n) {
  std::vector<Landmark> out;
  for (int i = 0; i < n; ++i) out.push_back({i, Eigen::Vector3d(i, 0.0, 1.0)});
  return out;
}

TEST(Appearance, IndexDescriptorsAreTheIdsAsTheOriginalToolHasThem) {
  const AppearanceConfig c;  // the defaults: index, 1 value, no noise, no look-alikes
  const auto d = landmark_descriptors(some_landmarks(5), c, 1);
  ASSERT_EQ(d.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    ASSERT_EQ(d[i].size(), 1);
    EXPECT_EQ(d[i][0], i);
  }
  // distinct landmarks are at least 1 apart: twice the original tool's 0.5 threshold
  EXPECT_EQ(descriptor_distance(d[1], d[2]), 1.0);
}

TEST(Appearance, RandomDescriptorsDependOnTheSeedOnly) {
  AppearanceConfig c;
  c.descriptors = "random";
  c.length = 8;
  const auto a = landmark_descriptors(some_landmarks(50), c, 3);
  const auto b = landmark_descriptors(some_landmarks(50), c, 3);
  const auto other = landmark_descriptors(some_landmarks(50), c, 4);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].size(), 8);
    EXPECT_EQ(a[i], b[i]);
    EXPECT_GE(a[i].minCoeff(), 0.0);
    EXPECT_LT(a[i].maxCoeff(), 1.0);
  }
  EXPECT_NE(a[0], other[0]);
}

TEST(Appearance, LookalikesCarryAnotherLandmarksDescriptor) {
  AppearanceConfig c;
  c.descriptors = "random";
  c.length = 4;
  c.lookalike_fraction = 0.2;
  const int n = 100;
  const auto d = landmark_descriptors(some_landmarks(n), c, 7);
  // every look-alike copies one of the 80 others: 80 distinct descriptors remain
  std::set<std::vector<double>> distinct;
  for (const auto& v : d) distinct.insert(std::vector<double>(v.data(), v.data() + v.size()));
  EXPECT_EQ(distinct.size(), 80u);
  int sharing = 0;
  for (int i = 0; i < n; ++i) {
    bool shared = false;
    for (int j = 0; j < n && !shared; ++j) shared = i != j && d[i] == d[j];
    sharing += shared;
  }
  EXPECT_GE(sharing, 21);  // 20 look-alikes and at least one original
  EXPECT_LE(sharing, 40);
  // all look-alikes: one original is left
  c.lookalike_fraction = 1.0;
  const auto all = landmark_descriptors(some_landmarks(n), c, 7);
  for (int i = 1; i < n; ++i) EXPECT_EQ(all[i], all[0]);
}

TEST(Appearance, ValidationNamesTheFieldAndRule) {
  AppearanceConfig c;
  c.length = 3;  // index descriptors have one value
  Validator v("appearance");
  c.validate(v);
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.issues()[0].field, "appearance.length");
  EXPECT_NE(v.issues()[0].rule.find("must be 1"), std::string::npos);
  c = {};
  c.descriptors = "sift";
  Validator w;
  c.validate(w);
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.issues()[0].field, "descriptors");
}

TEST(Appearance, DescriptorsOfDifferentLengthsNeverMatch) {
  EXPECT_TRUE(std::isinf(descriptor_distance(Descriptor::Zero(2), Descriptor::Zero(3))));
}

}  // namespace
}  // namespace explora

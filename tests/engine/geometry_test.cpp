#include "explora/geometry.h"

#include <gtest/gtest.h>

namespace explora {
namespace {

TEST(Geometry, RayHitsPerpendicularSegmentAtItsDistance) {
  const Segment wall{{3.0, -1.0}, {3.0, 1.0}};
  EXPECT_NEAR(ray_segment_distance({0.0, 0.0}, {1.0, 0.0}, wall), 3.0, 1e-12);
  // at 30 degrees the ray meets x = 3 at y = 3 tan(30) = 1.73, beyond the segment's end
  EXPECT_LT(ray_segment_distance({0.0, 0.0}, {std::cos(kPi / 6), std::sin(kPi / 6)}, wall), 0.0);
  // at 15 degrees it meets at y = 0.80, distance 3 / cos(15)
  EXPECT_NEAR(ray_segment_distance({0.0, 0.0}, {std::cos(kPi / 12), std::sin(kPi / 12)}, wall),
              3.0 / std::cos(kPi / 12), 1e-12);
  EXPECT_LT(ray_segment_distance({0.0, 0.0}, {-1.0, 0.0}, wall), 0.0);
}

TEST(Geometry, RayHitsDiagonalSegment) {
  // the line x + y = 4 from (0, 4) to (4, 0); a ray along the diagonal meets it at (2, 2)
  const Segment wall{{0.0, 4.0}, {4.0, 0.0}};
  const Eigen::Vector2d d = Eigen::Vector2d(1.0, 1.0).normalized();
  EXPECT_NEAR(ray_segment_distance({0.0, 0.0}, d, wall), 2.0 * std::sqrt(2.0), 1e-12);
}

TEST(Geometry, RayAlongCollinearSegmentHitsItsNearEnd) {
  const Segment wall{{2.0, 0.0}, {5.0, 0.0}};
  EXPECT_NEAR(ray_segment_distance({0.0, 0.0}, {1.0, 0.0}, wall), 2.0, 1e-12);
  EXPECT_LT(ray_segment_distance({0.0, 1e-3}, {1.0, 0.0}, wall), 0.0);
}

TEST(Geometry, SegmentsIntersectCrossingTouchingAndCollinear) {
  EXPECT_TRUE(segments_intersect({{0, 0}, {2, 2}}, {{0, 2}, {2, 0}}));
  EXPECT_FALSE(segments_intersect({{0, 0}, {1, 1}}, {{0, 3}, {3, 2}}));
  // touching at an endpoint counts
  EXPECT_TRUE(segments_intersect({{0, 0}, {1, 0}}, {{1, 0}, {1, 5}}));
  EXPECT_TRUE(segments_intersect({{0, 0}, {2, 0}}, {{1, 0}, {1, 5}}));
  // collinear: overlapping yes, disjoint no
  EXPECT_TRUE(segments_intersect({{0, 0}, {2, 0}}, {{1, 0}, {3, 0}}));
  EXPECT_FALSE(segments_intersect({{0, 0}, {1, 0}}, {{2, 0}, {3, 0}}));
  // parallel, apart
  EXPECT_FALSE(segments_intersect({{0, 0}, {2, 0}}, {{0, 1}, {2, 1}}));
}

TEST(Geometry, PointSegmentDistanceInsideAndBeyondTheEnds) {
  const Segment s{{0.0, 0.0}, {4.0, 0.0}};
  EXPECT_NEAR(point_segment_distance({2.0, 3.0}, s), 3.0, 1e-12);
  EXPECT_NEAR(point_segment_distance({7.0, 4.0}, s), 5.0, 1e-12);
  EXPECT_NEAR(point_segment_distance({-3.0, -4.0}, s), 5.0, 1e-12);
  EXPECT_NEAR(point_segment_distance({1.0, 1.0}, {{2.0, 2.0}, {2.0, 2.0}}), std::sqrt(2.0), 1e-12);
}

TEST(Geometry, PointInConvexAndConcavePolygons) {
  const std::vector<Eigen::Vector2d> square = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_TRUE(point_in_polygon({1.0, 1.0}, square));
  EXPECT_FALSE(point_in_polygon({3.0, 1.0}, square));
  EXPECT_FALSE(point_in_polygon({-0.1, 1.0}, square));
  // an L: the notch (1.5, 1.5) is outside, the arms inside
  const std::vector<Eigen::Vector2d> ell = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  EXPECT_TRUE(point_in_polygon({0.5, 1.5}, ell));
  EXPECT_TRUE(point_in_polygon({1.5, 0.5}, ell));
  EXPECT_FALSE(point_in_polygon({1.5, 1.5}, ell));
}

}  // namespace
}  // namespace explora

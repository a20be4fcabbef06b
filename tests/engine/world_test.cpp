#include "explora/world.h"

#include <gtest/gtest.h>

#include <cmath>

#include "explora/rng.h"
#include "support/worlds.h"

namespace explora {
namespace {

using testing::box_scenario;
using testing::box_walls;

// the nearest hit over every segment, the reference the bucket walk must reproduce
double brute_force_ray(const std::vector<Segment>& segs, const Eigen::Vector2d& o, double angle, double max_range) {
  const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
  double best = max_range;
  for (const Segment& s : segs) {
    const double t = ray_segment_distance(o, d, s);
    if (t >= 0.0 && t < best) best = t;
  }
  return best;
}

TEST(GridGeometry, CoveringAddsTheMarginOnEverySide) {
  const GridGeometry g = GridGeometry::covering({0.0, 0.0, 38.0, 26.0}, 0.1, 8.0);
  EXPECT_DOUBLE_EQ(g.origin_x, -8.0);
  EXPECT_DOUBLE_EQ(g.origin_y, -8.0);
  EXPECT_EQ(g.width, 540);
  EXPECT_EQ(g.height, 420);
  const GridGeometry h = GridGeometry::covering({0.0, 0.0, 1.05, 1.0}, 0.1, 0.0);
  EXPECT_EQ(h.width, 11);  // a partial cell still gets covered
  EXPECT_EQ(h.height, 10);
}

TEST(World, CastRayInABoxMatchesAnalyticDistances) {
  const Scenario s = box_scenario(10.0, 8.0);
  const World world(s, 0.1, 1.0);
  const Eigen::Vector2d o(5.0, 4.0);
  EXPECT_NEAR(world.cast_ray(o, 0.0, 20.0), 5.0, 1e-9);
  EXPECT_NEAR(world.cast_ray(o, kPi / 2, 20.0), 4.0, 1e-9);
  EXPECT_NEAR(world.cast_ray(o, kPi, 20.0), 5.0, 1e-9);
  EXPECT_NEAR(world.cast_ray(o, -kPi / 2, 20.0), 4.0, 1e-9);
  // 45 degrees meets the top wall y = 8 at x = 9
  EXPECT_NEAR(world.cast_ray(o, kPi / 4, 20.0), 4.0 * std::sqrt(2.0), 1e-9);
  // 30 degrees meets the right wall x = 10 at y = 4 + 5 tan(30)
  EXPECT_NEAR(world.cast_ray(o, kPi / 6, 20.0), 5.0 / std::cos(kPi / 6), 1e-9);
  // nothing within range
  EXPECT_DOUBLE_EQ(world.cast_ray(o, 0.0, 3.0), 3.0);
}

TEST(World, CastRayHitsDiagonalWalls) {
  Scenario s = box_scenario(10.0, 10.0);
  s.walls.push_back({{1.0, 7.0}, {7.0, 1.0}});  // x + y = 8
  const World world(s, 0.1, 0.5);
  EXPECT_NEAR(world.cast_ray({1.0, 1.0}, kPi / 4, 20.0), 3.0 * std::sqrt(2.0), 1e-9);
  // along +x from (1, 2) the wall is met at x = 6
  EXPECT_NEAR(world.cast_ray({1.0, 2.0}, 0.0, 20.0), 5.0, 1e-9);
}

TEST(World, CastRayAgreesWithBruteForceAmongRandomWalls) {
  Scenario s = box_scenario(20.0, 15.0);
  Rng rng(11);
  for (int i = 0; i < 60; ++i) {
    const Eigen::Vector2d a(rng.uniform(0.0, 20.0), rng.uniform(0.0, 15.0));
    const double ang = rng.uniform(-kPi, kPi), len = rng.uniform(0.2, 4.0);
    s.walls.push_back({a, a + len * Eigen::Vector2d(std::cos(ang), std::sin(ang))});
  }
  // walls on bucket edges and through bucket corners
  s.walls.push_back({{3.0, 2.0}, {3.0, 9.0}});
  s.walls.push_back({{4.0, 4.0}, {9.0, 9.0}});
  const World world(s, 0.1, 1.0);
  const auto segs = s.all_segments();
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector2d o(rng.uniform(0.0, 20.0), rng.uniform(0.0, 15.0));
    const double ang = rng.uniform(-kPi, kPi);
    ASSERT_NEAR(world.cast_ray(o, ang, 8.0), brute_force_ray(segs, o, ang, 8.0), 1e-9) << i;
  }
  // rays from integer points along the axes and diagonals, the bucket grid's worst case
  for (int x = 1; x < 20; ++x)
    for (int y = 1; y < 15; ++y)
      for (int k = 0; k < 8; ++k)
        ASSERT_NEAR(world.cast_ray({x, y}, k * kPi / 4, 30.0), brute_force_ray(segs, {x, y}, k * kPi / 4, 30.0), 1e-9);
}

// a real map's walls are its pixel faces, 5-10 cm long: the index then uses smaller buckets,
// which must not change a single distance
TEST(World, CastRayAmongManyShortWallsIsExactlyTheBruteForceNearest) {
  Scenario s = box_scenario(12.0, 9.0);
  Rng rng(5);
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector2d a(0.05 * std::floor(rng.uniform(0.0, 240.0)), 0.05 * std::floor(rng.uniform(0.0, 180.0)));
    s.walls.push_back({a, a + (i % 2 ? Eigen::Vector2d(0.05, 0.0) : Eigen::Vector2d(0.0, 0.05))});
  }
  const World world(s, 0.1, 1.0);
  const auto segs = s.all_segments();
  for (int i = 0; i < 1500; ++i) {
    const Eigen::Vector2d o(rng.uniform(0.0, 12.0), rng.uniform(0.0, 9.0));
    const double ang = rng.uniform(-kPi, kPi);
    ASSERT_EQ(world.cast_ray(o, ang, 6.0), brute_force_ray(segs, o, ang, 6.0)) << i;
  }
  // along the pixel faces and through their corners
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector2d o(0.05 * (k % 240), 0.05 * ((7 * k) % 180));
    for (int j = 0; j < 8; ++j) ASSERT_EQ(world.cast_ray(o, j * kPi / 4, 6.0), brute_force_ray(segs, o, j * kPi / 4, 6.0)) << k;
  }
}

TEST(World, LineOfSightBlockedByWallsExceptNearTheEnd) {
  Scenario s = box_scenario(10.0, 10.0);
  s.walls.push_back({{5.0, 2.0}, {5.0, 8.0}});
  const World world(s, 0.1, 0.5);
  EXPECT_FALSE(world.line_of_sight({2.0, 5.0}, {8.0, 5.0}, 0.0));
  EXPECT_TRUE(world.line_of_sight({2.0, 5.0}, {4.0, 5.0}, 0.0));
  EXPECT_TRUE(world.line_of_sight({2.0, 9.0}, {8.0, 9.0}, 0.0));  // passes above the wall's end
  // a target on the wall is seen only when hits near it are ignored
  EXPECT_FALSE(world.line_of_sight({2.0, 5.0}, {5.0, 5.0}, 0.0));
  EXPECT_TRUE(world.line_of_sight({2.0, 5.0}, {5.0, 5.0}, 0.05));
  // but the margin does not hide a wall well before the target
  EXPECT_FALSE(world.line_of_sight({2.0, 5.0}, {5.2, 5.0}, 0.05));
}

TEST(World, FootprintCollidesWithWallsBoundsAndEnclosedWalls) {
  Scenario s = box_scenario(10.0, 10.0);
  s.walls.push_back({{7.0, 7.0}, {7.1, 7.1}});  // a short wall that fits inside the footprint
  s.polygons.push_back({{2.0, 2.0}, {4.0, 2.0}, {4.0, 4.0}, {2.0, 4.0}});
  const World world(s, 0.1, 0.5);
  const std::vector<Eigen::Vector2d> fp = {{-0.25, 0.25}, {0.25, 0.25}, {0.25, -0.25}, {-0.25, -0.25}};
  EXPECT_FALSE(world.footprint_collides({5.0, 5.0, 0.3}, fp));
  EXPECT_TRUE(world.footprint_collides({9.8, 5.0, 0.0}, fp));        // crosses the right wall
  EXPECT_FALSE(world.footprint_collides({9.7, 5.0, 0.0}, fp));       // 5 cm from it
  EXPECT_TRUE(world.footprint_collides({9.7, 5.0, kPi / 4}, fp));    // rotated corner reaches it
  EXPECT_TRUE(world.footprint_collides({7.05, 7.05, 0.0}, fp));      // wall wholly inside
  EXPECT_TRUE(world.footprint_collides({3.0, 3.0, 0.0}, fp));        // inside the solid block
  EXPECT_TRUE(world.footprint_collides({4.1, 3.0, 0.0}, fp));        // touching its edge
  EXPECT_FALSE(world.footprint_collides({4.4, 3.0, 0.0}, fp));
}

// what a bumper reports (World::contact_point): where on the walls a colliding footprint touches
// them, nearest its centre
TEST(World, ContactPointIsTheTouchedWallNearestTheCentre) {
  Scenario s = box_scenario(10.0, 10.0);
  s.walls.push_back({{7.0, 7.0}, {7.1, 7.0}});  // a speck, wholly inside the footprint below
  s.polygons.push_back({{2.0, 2.0}, {4.0, 2.0}, {4.0, 4.0}, {2.0, 4.0}});
  const World world(s, 0.1, 0.5);
  const std::vector<Eigen::Vector2d> fp = {{-0.25, 0.25}, {0.25, 0.25}, {0.25, -0.25}, {-0.25, -0.25}};
  EXPECT_FALSE(world.contact_point({5.0, 5.0, 0.3}, fp).has_value());
  // pushed 5 cm into the right wall: the wall's point level with the centre
  const auto right = world.contact_point({9.8, 5.0, 0.0}, fp);
  ASSERT_TRUE(right.has_value());
  EXPECT_NEAR(right->x(), 10.0, 1e-12);
  EXPECT_NEAR(right->y(), 5.0, 1e-12);
  // a rotated corner only reaches the wall: the touched piece is the corner's, near y = 5
  const auto corner = world.contact_point({9.7, 5.0, kPi / 4}, fp);
  ASSERT_TRUE(corner.has_value());
  EXPECT_NEAR(corner->x(), 10.0, 1e-12);
  EXPECT_LT(std::abs(corner->y() - 5.0), 0.06);
  // the speck, from its nearest end
  const auto speck = world.contact_point({6.9, 6.9, 0.0}, fp);
  ASSERT_TRUE(speck.has_value());
  EXPECT_NEAR((*speck - Eigen::Vector2d(7.0, 7.0)).norm(), 0.0, 1e-12);
  // the solid block's edge
  const auto block = world.contact_point({4.2, 3.3, 0.0}, fp);
  ASSERT_TRUE(block.has_value());
  EXPECT_NEAR(block->x(), 4.0, 1e-12);
  EXPECT_NEAR(block->y(), 3.3, 1e-12);
  // every pose that collides has a contact, and every contact lies inside or on the footprint
  Rng rng(5);
  for (int k = 0; k < 2000; ++k) {
    const Pose2 pose{rng.uniform(0.0, 10.0), rng.uniform(0.0, 10.0), rng.uniform(-kPi, kPi)};
    const auto touch = world.contact_point(pose, fp);
    ASSERT_EQ(touch.has_value(), world.footprint_collides(pose, fp)) << pose.x << " " << pose.y << " " << pose.theta;
    if (!touch) continue;
    const Eigen::Vector2d local = pose.inverse_transform(*touch);
    EXPECT_LE(std::max(std::abs(local.x()), std::abs(local.y())), 0.25 + 1e-9) << pose.x << " " << pose.y;
  }
}

TEST(World, FootprintOutsideBoundsCollides) {
  Scenario s;
  s.bounds = {0.0, 0.0, 10.0, 10.0};  // no walls at all
  const World world(s, 0.1, 0.5);
  const std::vector<Eigen::Vector2d> fp = {{-0.25, 0.25}, {0.25, 0.25}, {0.25, -0.25}, {-0.25, -0.25}};
  EXPECT_FALSE(world.footprint_collides({5.0, 5.0, 0.0}, fp));
  EXPECT_TRUE(world.footprint_collides({0.1, 5.0, 0.0}, fp));
}

TEST(World, ClearanceIsTheDistanceToTheNearestWall) {
  Scenario s = box_scenario(20.0, 15.0);
  s.walls.push_back({{6.0, 3.0}, {12.0, 9.0}});
  const World world(s, 0.1, 0.5);
  EXPECT_NEAR(world.clearance({10.0, 1.0}), 1.0, 1e-12);
  // the diagonal wall lies on y = x - 3, |10 - 7.5 - 3| / sqrt(2) away
  EXPECT_NEAR(world.clearance({10.0, 7.5}), 0.5 / std::sqrt(2.0), 1e-12);
  Rng rng(5);
  const auto segs = s.all_segments();
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d p(rng.uniform(-1.0, 21.0), rng.uniform(-1.0, 16.0));
    double best = 1e300;
    for (const Segment& seg : segs) best = std::min(best, point_segment_distance(p, seg));
    ASSERT_NEAR(world.clearance(p), best, 1e-12);
  }
}

TEST(World, WallWithinAgreesWithTheClearance) {
  Scenario s = box_scenario(20.0, 15.0);
  s.walls.push_back({{6.0, 3.0}, {12.0, 9.0}});
  const World world(s, 0.1, 0.5);
  Rng rng(7);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d p(rng.uniform(-1.0, 21.0), rng.uniform(-1.0, 16.0));
    const double r = rng.uniform(0.0, 3.0);
    ASSERT_EQ(world.wall_within(p, r), world.clearance(p) < r) << p.transpose() << " r " << r;
  }
}

TEST(World, PassableCellsKeepTheRadiusFromWallsAndBoundsAndJoinOnlyThroughWideDoors) {
  // two 5 m x 4 m rooms side by side; the wall x = 5 has a door at y 1.5..1.5+w
  const auto door_passable = [](double w) {
    Scenario s = box_scenario(10.0, 4.0);
    s.walls.push_back({{5.0, 0.0}, {5.0, 1.5}});
    s.walls.push_back({{5.0, 1.5 + w}, {5.0, 4.0}});
    const World world(s, 0.1, 0.5);
    const std::vector<std::uint8_t> pass = world.passable(0.3);
    const GridGeometry& g = world.geometry();
    for (int i = 0; i < g.size(); ++i) {
      if (!pass[i]) continue;
      const Eigen::Vector2d c = g.cell_center(i);
      EXPECT_GE(world.clearance(c), 0.3);
      EXPECT_TRUE(c.x() >= 0.3 && c.x() <= 9.7 && c.y() >= 0.3 && c.y() <= 3.7) << c.transpose();
    }
    // the door's middle column of cells, x 4.95..5.05
    bool through = false;
    for (int iy = 0; iy < g.height; ++iy) through = through || pass[g.index(g.world_to_cell_x(5.0), iy)];
    return through;
  };
  EXPECT_FALSE(door_passable(0.55));  // 0.275 m from each jamb at best
  EXPECT_TRUE(door_passable(0.7));
}

// the explored metric's space (issue 18, item 1): what the footprint reaches, with its clearance
TEST(World, FootprintReachableSpaceStopsAtDoorsTheFootprintDoesNotPass) {
  const auto rooms = [](double door) {
    Scenario s = box_scenario(10.0, 4.0);
    s.walls.push_back({{5.0, 0.0}, {5.0, 1.5}});
    s.walls.push_back({{5.0, 1.5 + door}, {5.0, 4.0}});
    return s;
  };
  for (const double door : {0.55, 0.9}) {
    const Scenario s = rooms(door);
    const World world(s, 0.1, 0.5);
    const GridGeometry& g = world.geometry();
    const std::vector<std::uint8_t> reach = world.footprint_reachable({{2.0, 2.0, 0.0}}, 0.3);
    const std::vector<std::uint8_t> point = world.reachable_free({{2.0, 2.0, 0.0}});
    int left = 0, left_point = 0, beyond_door = 0, beyond_door_point = 0;
    for (int i = 0; i < g.size(); ++i) {
      const Eigen::Vector2d c = g.cell_center(i);
      if (reach[i]) {
        ASSERT_TRUE(point[i]) << "a footprint reaches only what a point reaches";
      }
      if (c.x() < 5.0) {
        left_point += point[i];
        left += reach[i];
        // what the body with its clearance cannot sweep hugs a wall
        if (point[i] && !reach[i]) {
          EXPECT_LT(world.clearance(c), 0.3) << c.transpose();
        }
      } else if (c.x() > 5.4) {
        beyond_door_point += point[i];
        beyond_door += reach[i];
      }
    }
    EXPECT_GE(left, left_point - 20) << door;
    if (door < 0.6) {
      EXPECT_GT(beyond_door_point, 1500) << "a point passes the 0.55 m door";
      EXPECT_EQ(beyond_door, 0) << "the footprint does not";
    } else {
      EXPECT_GE(beyond_door, beyond_door_point - 20) << "behind a 0.9 m door";
    }
  }
  // a start 0.2 m from a wall (nearer than the radius) still reaches its room
  const Scenario s = rooms(0.55);
  const World world(s, 0.1, 0.5);
  int n = 0, from_middle = 0;
  for (const auto v : world.footprint_reachable({{0.2, 2.0, 0.0}}, 0.3)) n += v;
  for (const auto v : world.footprint_reachable({{2.0, 2.0, 0.0}}, 0.3)) from_middle += v;
  EXPECT_EQ(n, from_middle);
  EXPECT_GT(n, 1800);
}

TEST(World, TruthRasterHasNoDiagonalLeaks) {
  // a square room rotated by various angles inside an outer box: its inside must not be
  // 8-connected to the outside through the rasterised walls
  for (const double angle : {0.0, 0.3, kPi / 4, 1.1}) {
    Scenario s = box_scenario(12.0, 12.0);
    const Eigen::Vector2d c(6.0, 6.0);
    std::vector<Eigen::Vector2d> corners;
    for (int k = 0; k < 4; ++k) {
      const double a = angle + kPi / 4 + k * kPi / 2;
      corners.push_back(c + 3.0 * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
    for (int k = 0; k < 4; ++k) s.walls.push_back({corners[k], corners[(k + 1) % 4]});
    const World world(s, 0.1, 1.0);
    const GridGeometry& g = world.geometry();
    const auto inside = world.reachable_free({{6.0, 6.0, 0.0}});
    const auto outside = world.reachable_free({{0.5, 0.5, 0.0}});
    int n_inside = 0, n_outside = 0;
    for (int i = 0; i < g.size(); ++i) {
      ASSERT_FALSE(inside[i] && outside[i]) << "leak at angle " << angle;
      n_inside += inside[i];
      n_outside += outside[i];
    }
    // the room is 18 m^2 (1800 cells) less its wall cells; the outside 144 - 18 m^2
    EXPECT_GT(n_inside, 1500);
    EXPECT_LT(n_inside, 1800);
    EXPECT_GT(n_outside, 11500);
    EXPECT_LT(n_outside, 12600);
  }
}

TEST(World, TruthRasterMarksWallsAndFillsSolidPolygons) {
  Scenario s = box_scenario(10.0, 10.0);
  s.polygons.push_back({{2.0, 2.0}, {4.0, 2.0}, {3.0, 4.0}});
  const World world(s, 0.1, 0.5);
  const GridGeometry& g = world.geometry();
  const auto& occ = world.occupied();
  EXPECT_EQ(occ[g.index_at(5.05, 0.0)], 1);     // on the bottom wall
  EXPECT_EQ(occ[g.index_at(3.05, 2.55)], 1);    // inside the triangle
  EXPECT_EQ(occ[g.index_at(5.05, 5.05)], 0);    // open floor
  EXPECT_EQ(occ[g.index_at(2.15, 3.85)], 0);    // beside the triangle's apex
  const auto reach = world.reachable_free({{5.0, 5.0, 0.0}});
  EXPECT_EQ(reach[g.index_at(3.05, 2.55)], 0);
  EXPECT_EQ(reach[g.index_at(-0.25, 5.0)], 0);  // the margin outside the bounds is never reachable
}

TEST(World, LandmarksNearMatchesBruteForce) {
  Scenario s = box_scenario(20.0, 15.0);
  Rng rng(9);
  for (int i = 0; i < 400; ++i)
    s.landmarks.push_back({i, {rng.uniform(0.0, 20.0), rng.uniform(0.0, 15.0), 1.0}});
  const World world(s, 0.1, 0.5);
  std::vector<int> got;
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector2d p(rng.uniform(-2.0, 22.0), rng.uniform(-2.0, 17.0));
    const double r = rng.uniform(0.5, 6.0);
    world.landmarks_near(p, r, got);
    std::vector<int> want;
    for (int i = 0; i < 400; ++i)
      if ((s.landmarks[i].position.head<2>() - p).norm() <= r) want.push_back(i);
    ASSERT_EQ(got, want);
  }
}

}  // namespace
}  // namespace explora

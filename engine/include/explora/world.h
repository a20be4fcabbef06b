// The simulator's truth: exact wall segments with a bucket index for fast ray casting, a truth
// raster for metrics, and footprint collision checks. Only the simulator and the metrics see it;
// estimators and planners never do.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "explora/geometry.h"
#include "explora/grid_geometry.h"
#include "explora/scenario.h"

namespace explora {

class World {
 public:
  /// Largest side of the buckets of the ray-casting index: a few walls per bucket in building-like
  /// scenarios. Worlds of many short walls (a real map's pixel faces) get smaller buckets, down to
  /// kMinBucketSize, so that a ray tests fewer walls; the side never changes a result.
  static constexpr double kBucketSize = 1.0;      // m
  static constexpr double kMinBucketSize = 0.25;  // m
  /// Side of the buckets of the landmark hash.
  static constexpr double kLandmarkBucketSize = 1.0;  // m

  /// Compiles the scenario at the given raster resolution (m/cell), with `margin` metres of
  /// raster beyond the scenario bounds.
  World(const Scenario& scenario, double resolution, double margin);

  const Scenario& scenario() const { return *scenario_; }
  const GridGeometry& geometry() const { return geometry_; }
  const std::vector<Segment>& segments() const { return segments_; }
  const std::vector<Landmark>& landmarks() const { return scenario_->landmarks; }

  /// Distance from origin along heading `angle` (rad, world frame) to the first wall, or
  /// max_range when nothing is hit within it.
  double cast_ray(const Eigen::Vector2d& origin, double angle, double max_range) const;
  /// The same along the unit vector (cos angle, sin angle), for callers that keep it.
  double cast_ray_along(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction, double max_range) const;
  /// True when the straight line a->b crosses no wall, ignoring hits within `end_margin` of b.
  bool line_of_sight(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double end_margin) const;
  /// True when the footprint (robot-frame polygon) at pose touches a wall or leaves the bounds.
  bool footprint_collides(const Pose2& pose, const std::vector<Eigen::Vector2d>& footprint) const;
  /// Where a footprint at `pose` that collides touches the walls: the point nearest the pose's
  /// position of the walls (segments, solid polygons' edges) inside or on the footprint, or the
  /// bounds where the footprint leaves them; nothing when the footprint collides with nothing.
  /// This is what a bumper reports (the trial marks it in the team's grid, grid.bumper_contacts).
  std::optional<Eigen::Vector2d> contact_point(const Pose2& pose, const std::vector<Eigen::Vector2d>& footprint) const;
  /// Where unicycle motion (v, w) over dt takes a robot with this footprint, as far as the walls
  /// allow: the whole motion, else the turn alone (turning in place may still be possible), else
  /// nowhere. `blocked` says whether the whole motion was refused.
  Pose2 move_footprint(const Pose2& from, double v, double w, double dt, const std::vector<Eigen::Vector2d>& footprint,
                       bool& blocked) const;
  /// Distance from p to the nearest wall.
  double clearance(const Eigen::Vector2d& p) const;
  /// True when a wall passes nearer than radius to p (the buckets within radius only).
  bool wall_within(const Eigen::Vector2d& p, double radius) const;

  /// Truth raster: 1 where a wall or a solid polygon covers the cell, 0 elsewhere.
  const std::vector<std::uint8_t>& occupied() const { return occupied_; }
  /// Free cells 8-connected (through free cells) to any of the given poses: the reachable free
  /// space the explored-fraction metric is measured against. 1 = reachable.
  std::vector<std::uint8_t> reachable_free(const std::vector<Pose2>& from) const;
  /// Cells where a robot's centre can stand `radius` m from every wall (RobotConfig's
  /// passage_radius()): free, inside the bounds, their centre at least radius from every wall
  /// segment. 1 = passable. Their 8-connected components are the places a robot of that
  /// footprint can get to from one another (issue 18: the one definition of reachable).
  std::vector<std::uint8_t> passable(double radius) const;
  /// The free space a robot whose centre keeps `radius` (RobotConfig::passage_radius()) from the
  /// walls can reach from the given poses: the passable() component of each pose's cell (or of
  /// the nearest passable cell within 2 radius, for a start closer to a wall than that), grown by
  /// the radius, on free cells. What the explored-fraction metric is measured against, the same
  /// space the placement draws starts in: a room whose door the footprint does not pass is not
  /// counted as unexplored. 1 = reachable.
  std::vector<std::uint8_t> footprint_reachable(const std::vector<Pose2>& from, double radius) const;
  /// Landmark indices (into landmarks()) within `radius` of p, by a spatial hash.
  void landmarks_near(const Eigen::Vector2d& p, double radius, std::vector<int>& out) const;

 private:
  /// Calls touch(segment) for each wall segment that the polygon (world frame) touches, until it
  /// returns true; returns whether one did.
  template <class F> bool touching_segments(const std::vector<Eigen::Vector2d>& polygon, F&& touch) const;
  template <class F> void walk_buckets(const Eigen::Vector2d& a, const Eigen::Vector2d& b, F&& visit) const;

  /// A wall with what every ray test of it needs computed once (the same arithmetic as
  /// ray_segment_distance, so the same distances to the bit).
  struct RayWall {
    Eigen::Vector2d a, b, e;   // ends, and e = b - a
    double parallel_tolerance;  // 1e-12 |e|
  };
  double ray_wall_distance(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction, const RayWall& wall) const;

  const Scenario* scenario_;
  GridGeometry geometry_;
  std::vector<Segment> segments_;
  std::vector<RayWall> ray_walls_;  // segments_, prepared
  std::vector<std::uint8_t> occupied_;
  // uniform bucket grid over the bounds, each bucket listing the segments that cross it
  double bucket_size_ = 1.0;
  double bucket_x0_ = 0.0, bucket_y0_ = 0.0;
  int buckets_x_ = 0, buckets_y_ = 0;
  std::vector<int> bucket_start_;   // CSR offsets, size buckets_x_*buckets_y_+1
  std::vector<int> bucket_items_;   // segment indices
  // the landmark hash, on its own buckets of kLandmarkBucketSize
  double landmark_x0_ = 0.0, landmark_y0_ = 0.0;
  int landmark_buckets_x_ = 0, landmark_buckets_y_ = 0;
  std::vector<int> landmark_bucket_start_;
  std::vector<int> landmark_bucket_items_;
};

}  // namespace explora

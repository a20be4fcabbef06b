// Planar geometry shared by the simulator, the estimators and the planners.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace explora {

inline constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle to (-pi, pi].
inline double wrap_angle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

/// A planar pose: position in metres, heading in radians (counter-clockwise from +x).
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Eigen::Vector2d position() const { return {x, y}; }
  /// Maps a point from this pose's frame to the world frame.
  Eigen::Vector2d transform(const Eigen::Vector2d& local) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * local.x() - s * local.y(), y + s * local.x() + c * local.y()};
  }
  /// Maps a world point into this pose's frame.
  Eigen::Vector2d inverse_transform(const Eigen::Vector2d& world) const {
    const double c = std::cos(theta), s = std::sin(theta);
    const double dx = world.x() - x, dy = world.y() - y;
    return {c * dx + s * dy, -s * dx + c * dy};
  }
  bool operator==(const Pose2&) const = default;
};

/// A wall: the straight segment from a to b, in metres.
struct Segment {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
};

/// Axis-aligned rectangle in metres.
struct Bounds {
  double xmin = 0.0;
  double ymin = 0.0;
  double xmax = 0.0;
  double ymax = 0.0;
  double width() const { return xmax - xmin; }
  double height() const { return ymax - ymin; }
  bool contains(double x, double y) const { return x >= xmin && x <= xmax && y >= ymin && y <= ymax; }
};

/// Distance along the ray origin + t*direction (direction of unit length) to segment s, or a
/// negative value when the ray misses it.
double ray_segment_distance(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                            const Segment& s);

/// True when the closed segments p and q intersect (touching counts).
bool segments_intersect(const Segment& p, const Segment& q);

/// Distance from point p to segment s.
double point_segment_distance(const Eigen::Vector2d& p, const Segment& s);

/// True when p lies inside the simple polygon (even-odd rule); points on the edge may go either way.
bool point_in_polygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& polygon);

}  // namespace explora

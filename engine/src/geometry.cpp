// Planar geometry primitives: exact tests on segments, used by ray casting, visibility and collision.
#include "explora/geometry.h"

#include <algorithm>

namespace explora {
namespace {

inline double cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); }

// sign of the turn a -> b -> c: +1 left, -1 right, 0 collinear
inline int orientation(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const double v = cross(b - a, c - a);
  return (v > 0.0) - (v < 0.0);
}

// c lies within the bounding box of a-b (used once a, b, c are known to be collinear)
inline bool in_box(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return c.x() >= std::min(a.x(), b.x()) && c.x() <= std::max(a.x(), b.x()) &&
         c.y() >= std::min(a.y(), b.y()) && c.y() <= std::max(a.y(), b.y());
}

}  // namespace

double ray_segment_distance(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                            const Segment& s) {
  const Eigen::Vector2d e = s.b - s.a;
  const Eigen::Vector2d w = s.a - origin;
  const double denom = cross(direction, e);
  const double scale = e.norm();
  if (std::abs(denom) <= 1e-12 * scale) {
    // parallel: only a collinear segment can be hit, at its nearest point ahead of the origin
    if (std::abs(cross(w, direction)) > 1e-12 * std::max(1.0, w.norm())) return -1.0;
    const double ta = w.dot(direction);
    const double tb = (s.b - origin).dot(direction);
    if (ta >= 0.0 && tb >= 0.0) return std::min(ta, tb);
    if (ta >= 0.0 || tb >= 0.0) return 0.0;  // the origin sits on the segment
    return -1.0;
  }
  const double t = cross(w, e) / denom;
  const double u = cross(w, direction) / denom;
  if (t < 0.0 || u < 0.0 || u > 1.0) return -1.0;
  return t;
}

bool segments_intersect(const Segment& p, const Segment& q) {
  const int o1 = orientation(p.a, p.b, q.a);
  const int o2 = orientation(p.a, p.b, q.b);
  const int o3 = orientation(q.a, q.b, p.a);
  const int o4 = orientation(q.a, q.b, p.b);
  if (o1 != o2 && o3 != o4) return true;
  // touching and collinear overlaps
  if (o1 == 0 && in_box(p.a, p.b, q.a)) return true;
  if (o2 == 0 && in_box(p.a, p.b, q.b)) return true;
  if (o3 == 0 && in_box(q.a, q.b, p.a)) return true;
  if (o4 == 0 && in_box(q.a, q.b, p.b)) return true;
  return false;
}

double point_segment_distance(const Eigen::Vector2d& p, const Segment& s) {
  const Eigen::Vector2d e = s.b - s.a;
  const double len2 = e.squaredNorm();
  if (len2 <= 0.0) return (p - s.a).norm();
  const double u = std::clamp((p - s.a).dot(e) / len2, 0.0, 1.0);
  return (p - (s.a + u * e)).norm();
}

bool point_in_polygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& polygon) {
  bool inside = false;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    // edge straddles the horizontal line through p, and the crossing lies right of p
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}

}  // namespace explora

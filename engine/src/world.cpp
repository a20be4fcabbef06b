// The simulator's truth: wall segments in a uniform bucket grid (CSR) for ray casting by a DDA
// over buckets, a supercover truth raster, footprint collision and a landmark spatial hash.
#include "explora/world.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "explora/robot.h"

namespace explora {
namespace {

constexpr double kBucketEps = 1e-6;  // m; segments on a bucket edge go into both buckets

// Liang-Barsky: narrows [t0, t1] of a + t d to the box; false when nothing is left.
bool clip_to_box(const Eigen::Vector2d& a, const Eigen::Vector2d& d, double xmin, double ymin, double xmax,
                 double ymax, double& t0, double& t1) {
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x() - xmin, xmax - a.x(), a.y() - ymin, ymax - a.y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0.0) {
      if (r > t1) return false;
      t0 = std::max(t0, r);
    } else {
      if (r < t0) return false;
      t1 = std::min(t1, r);
    }
  }
  return t0 <= t1;
}

}  // namespace

World::World(const Scenario& scenario, double resolution, double margin)
    : scenario_(&scenario),
      geometry_(GridGeometry::covering(scenario.bounds, resolution, margin)),
      segments_(scenario.all_segments()) {
  // the bucket grid spans the bounds, every wall and every landmark
  const Bounds extent = scenario.extent();
  // twice the mean wall length: long walls (drawn buildings) keep the largest buckets, a map's
  // pixel faces get small ones
  double total_length = 0.0;
  for (const Segment& s : segments_) total_length += (s.b - s.a).norm();
  bucket_size_ = segments_.empty() ? kBucketSize
                                   : std::clamp(2.0 * total_length / static_cast<double>(segments_.size()), kMinBucketSize, kBucketSize);
  ray_walls_.reserve(segments_.size());
  for (const Segment& s : segments_) {
    const Eigen::Vector2d e = s.b - s.a;
    ray_walls_.push_back({s.a, s.b, e, 1e-12 * e.norm()});
  }
  bucket_x0_ = extent.xmin - 1e-3;
  bucket_y0_ = extent.ymin - 1e-3;
  buckets_x_ = std::max(1, static_cast<int>(std::ceil((extent.xmax + 1e-3 - bucket_x0_) / bucket_size_)));
  buckets_y_ = std::max(1, static_cast<int>(std::ceil((extent.ymax + 1e-3 - bucket_y0_) / bucket_size_)));
  const int nb = buckets_x_ * buckets_y_;
  auto bx = [&](double x) {
    return std::clamp(static_cast<int>(std::floor((x - bucket_x0_) / bucket_size_)), 0, buckets_x_ - 1);
  };
  auto by = [&](double y) {
    return std::clamp(static_cast<int>(std::floor((y - bucket_y0_) / bucket_size_)), 0, buckets_y_ - 1);
  };

  // segments into every bucket whose (slightly grown) box they touch; two passes build the CSR
  bucket_start_.assign(nb + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> fill;
    if (pass == 1) {
      for (int i = 0; i < nb; ++i) bucket_start_[i + 1] += bucket_start_[i];
      bucket_items_.assign(bucket_start_[nb], 0);
      fill.assign(bucket_start_.begin(), bucket_start_.end() - 1);
    }
    for (int si = 0; si < static_cast<int>(segments_.size()); ++si) {
      const Segment& s = segments_[si];
      const Eigen::Vector2d d = s.b - s.a;
      const int x0 = bx(std::min(s.a.x(), s.b.x()) - kBucketEps), x1 = bx(std::max(s.a.x(), s.b.x()) + kBucketEps);
      const int y0 = by(std::min(s.a.y(), s.b.y()) - kBucketEps), y1 = by(std::max(s.a.y(), s.b.y()) + kBucketEps);
      for (int iy = y0; iy <= y1; ++iy) {
        for (int ix = x0; ix <= x1; ++ix) {
          double t0 = 0.0, t1 = 1.0;
          const double cx = bucket_x0_ + ix * bucket_size_, cy = bucket_y0_ + iy * bucket_size_;
          if (!clip_to_box(s.a, d, cx - kBucketEps, cy - kBucketEps, cx + bucket_size_ + kBucketEps,
                           cy + bucket_size_ + kBucketEps, t0, t1))
            continue;
          const int b = iy * buckets_x_ + ix;
          if (pass == 0) {
            ++bucket_start_[b + 1];
          } else {
            bucket_items_[fill[b]++] = si;
          }
        }
      }
    }
  }

  // landmarks hashed into buckets of their own
  landmark_x0_ = extent.xmin - 1e-3;
  landmark_y0_ = extent.ymin - 1e-3;
  landmark_buckets_x_ = std::max(1, static_cast<int>(std::ceil((extent.xmax + 1e-3 - landmark_x0_) / kLandmarkBucketSize)));
  landmark_buckets_y_ = std::max(1, static_cast<int>(std::ceil((extent.ymax + 1e-3 - landmark_y0_) / kLandmarkBucketSize)));
  const int nl = landmark_buckets_x_ * landmark_buckets_y_;
  auto lbucket = [&](const Eigen::Vector3d& p) {
    const int ix = std::clamp(static_cast<int>(std::floor((p.x() - landmark_x0_) / kLandmarkBucketSize)), 0, landmark_buckets_x_ - 1);
    const int iy = std::clamp(static_cast<int>(std::floor((p.y() - landmark_y0_) / kLandmarkBucketSize)), 0, landmark_buckets_y_ - 1);
    return iy * landmark_buckets_x_ + ix;
  };
  landmark_bucket_start_.assign(nl + 1, 0);
  const auto& lms = scenario.landmarks;
  for (const Landmark& l : lms) ++landmark_bucket_start_[lbucket(l.position) + 1];
  for (int i = 0; i < nl; ++i) landmark_bucket_start_[i + 1] += landmark_bucket_start_[i];
  landmark_bucket_items_.assign(lms.size(), 0);
  {
    std::vector<int> fill(landmark_bucket_start_.begin(), landmark_bucket_start_.end() - 1);
    for (int i = 0; i < static_cast<int>(lms.size()); ++i) landmark_bucket_items_[fill[lbucket(lms[i].position)]++] = i;
  }

  // truth raster: supercover lines keep every wall 4-connected, so no diagonal gap lets a flood
  // fill (or a metric) leak through
  occupied_.assign(geometry_.size(), 0);
  const GridGeometry& g = geometry_;
  auto mark = [&](int ix, int iy) {
    if (g.in_bounds(ix, iy)) occupied_[g.index(ix, iy)] = 1;
  };
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // the map's walls (the last map_wall_count of scenario.walls) are rasterised from the map below
  const std::size_t map_begin = scenario.walls.size() - scenario.map_wall_count;
  for (std::size_t si = 0; si < segments_.size(); ++si) {
    if (si >= map_begin && si < scenario.walls.size()) continue;
    const Segment& s = segments_[si];
    const double ax = (s.a.x() - g.origin_x) / g.resolution, ay = (s.a.y() - g.origin_y) / g.resolution;
    const double dx = (s.b.x() - g.origin_x) / g.resolution - ax, dy = (s.b.y() - g.origin_y) / g.resolution - ay;
    int ix = static_cast<int>(std::floor(ax)), iy = static_cast<int>(std::floor(ay));
    const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
    double tmx = dx != 0.0 ? ((sx > 0 ? ix + 1 : ix) - ax) / dx : kInf;
    double tmy = dy != 0.0 ? ((sy > 0 ? iy + 1 : iy) - ay) / dy : kInf;
    const double tdx = dx != 0.0 ? 1.0 / std::abs(dx) : kInf, tdy = dy != 0.0 ? 1.0 / std::abs(dy) : kInf;
    mark(ix, iy);
    while (std::min(tmx, tmy) <= 1.0) {
      if (std::abs(tmx - tmy) < 1e-9) {
        // through a cell corner: both side cells, so the line stays 4-connected
        mark(ix + sx, iy);
        mark(ix, iy + sy);
        ix += sx;
        iy += sy;
        tmx += tdx;
        tmy += tdy;
      } else if (tmx < tmy) {
        ix += sx;
        tmx += tdx;
      } else {
        iy += sy;
        tmy += tdy;
      }
      mark(ix, iy);
    }
  }
  for (const auto& poly : scenario.polygons) {
    if (poly.size() < 3) continue;
    double pxmin = kInf, pymin = kInf, pxmax = -kInf, pymax = -kInf;
    for (const auto& v : poly) {
      pxmin = std::min(pxmin, v.x());
      pymin = std::min(pymin, v.y());
      pxmax = std::max(pxmax, v.x());
      pymax = std::max(pymax, v.y());
    }
    const int x0 = std::max(0, g.world_to_cell_x(pxmin)), x1 = std::min(g.width - 1, g.world_to_cell_x(pxmax));
    const int y0 = std::max(0, g.world_to_cell_y(pymin)), y1 = std::min(g.height - 1, g.world_to_cell_y(pymax));
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix)
        if (point_in_polygon(g.cell_center(ix, iy), poly)) occupied_[g.index(ix, iy)] = 1;
  }
  // a map world: a cell is solid where any map cell under it is not free, so the reachable space
  // and the truth grid follow the map whatever the two resolutions (the map's own boundary walls
  // lie on cell faces and are not rasterised above, or they would eat a row of free cells)
  if (const OccupancyMap* map = scenario.map.get()) {
    const GridGeometry& mg = map->geometry;
    constexpr double kInset = 1e-7;  // m; cells that only share an edge do not overlap
    for (int iy = 0; iy < g.height; ++iy) {
      const double y0 = g.origin_y + iy * g.resolution + kInset, y1 = y0 + g.resolution - 2 * kInset;
      const int my0 = std::max(0, mg.world_to_cell_y(y0)), my1 = std::min(mg.height - 1, mg.world_to_cell_y(y1));
      for (int ix = 0; ix < g.width; ++ix) {
        const double x0 = g.origin_x + ix * g.resolution + kInset, x1 = x0 + g.resolution - 2 * kInset;
        const int mx0 = std::max(0, mg.world_to_cell_x(x0)), mx1 = std::min(mg.width - 1, mg.world_to_cell_x(x1));
        bool solid = false;
        for (int my = my0; my <= my1 && !solid; ++my)
          for (int mx = mx0; mx <= mx1 && !solid; ++mx) solid = map->at(mx, my) != kMapFree;
        if (solid) occupied_[g.index(ix, iy)] = 1;
      }
    }
  }
}

// Amanatides-Woo over buckets along a + s (b - a), s in [0, 1]. visit(bucket, s_exit) returns true
// to stop; s_exit is where the line leaves that bucket, so everything before it has been visited.
template <class F>
void World::walk_buckets(const Eigen::Vector2d& a, const Eigen::Vector2d& b, F&& visit) const {
  const Eigen::Vector2d d = b - a;
  double s0 = 0.0, s1 = 1.0;
  const double gx1 = bucket_x0_ + buckets_x_ * bucket_size_, gy1 = bucket_y0_ + buckets_y_ * bucket_size_;
  // a line inside the box clips to [0, 1] (what clip_to_box gives it too): most rays are inside
  const auto inside = [&](const Eigen::Vector2d& p) {
    return p.x() >= bucket_x0_ && p.x() <= gx1 && p.y() >= bucket_y0_ && p.y() <= gy1;
  };
  if (!(inside(a) && inside(b)) && !clip_to_box(a, d, bucket_x0_, bucket_y0_, gx1, gy1, s0, s1)) return;
  const Eigen::Vector2d p = a + s0 * d;
  int ix = std::clamp(static_cast<int>(std::floor((p.x() - bucket_x0_) / bucket_size_)), 0, buckets_x_ - 1);
  int iy = std::clamp(static_cast<int>(std::floor((p.y() - bucket_y0_) / bucket_size_)), 0, buckets_y_ - 1);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int sx = d.x() > 0 ? 1 : -1, sy = d.y() > 0 ? 1 : -1;
  double tmx = d.x() != 0.0 ? (bucket_x0_ + (sx > 0 ? ix + 1 : ix) * bucket_size_ - a.x()) / d.x() : kInf;
  double tmy = d.y() != 0.0 ? (bucket_y0_ + (sy > 0 ? iy + 1 : iy) * bucket_size_ - a.y()) / d.y() : kInf;
  const double tdx = d.x() != 0.0 ? bucket_size_ / std::abs(d.x()) : kInf;
  const double tdy = d.y() != 0.0 ? bucket_size_ / std::abs(d.y()) : kInf;
  for (;;) {
    const double s_exit = std::min({tmx, tmy, s1});
    if (visit(iy * buckets_x_ + ix, s_exit)) return;
    if (s_exit >= s1) return;
    if (tmx < tmy) {
      ix += sx;
      tmx += tdx;
      if (ix < 0 || ix >= buckets_x_) return;
    } else {
      iy += sy;
      tmy += tdy;
      if (iy < 0 || iy >= buckets_y_) return;
    }
  }
}

inline double World::ray_wall_distance(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                                       const RayWall& wall) const {
  // ray_segment_distance's arithmetic with e and the tolerance computed once; u is tested before
  // t is divided out, since most walls of a bucket lie beside the ray
  const Eigen::Vector2d& e = wall.e;
  const Eigen::Vector2d w = wall.a - origin;
  const double denom = direction.x() * e.y() - direction.y() * e.x();
  if (std::abs(denom) <= wall.parallel_tolerance) return ray_segment_distance(origin, direction, Segment{wall.a, wall.b});
  const double u = (w.x() * direction.y() - w.y() * direction.x()) / denom;
  if (u < 0.0 || u > 1.0) return -1.0;
  const double t = (w.x() * e.y() - w.y() * e.x()) / denom;
  return t < 0.0 ? -1.0 : t;
}

double World::cast_ray(const Eigen::Vector2d& origin, double angle, double max_range) const {
  return cast_ray_along(origin, Eigen::Vector2d(std::cos(angle), std::sin(angle)), max_range);
}

double World::cast_ray_along(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir, double max_range) const {
  double best = std::numeric_limits<double>::infinity();
  walk_buckets(origin, origin + max_range * dir, [&](int bucket, double s_exit) {
    for (int k = bucket_start_[bucket]; k < bucket_start_[bucket + 1]; ++k) {
      const double t = ray_wall_distance(origin, dir, ray_walls_[static_cast<std::size_t>(bucket_items_[k])]);
      if (t >= 0.0 && t < best) best = t;
    }
    return best <= s_exit * max_range + 1e-9;
  });
  return best < max_range ? best : max_range;
}

bool World::line_of_sight(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double end_margin) const {
  const double len = (b - a).norm();
  if (len <= 1e-12) return true;
  const Eigen::Vector2d dir = (b - a) / len;
  const double limit = len - end_margin;
  if (limit <= 0.0) return true;
  bool blocked = false;
  walk_buckets(a, b, [&](int bucket, double s_exit) {
    for (int k = bucket_start_[bucket]; k < bucket_start_[bucket + 1]; ++k) {
      const double t = ray_wall_distance(a, dir, ray_walls_[static_cast<std::size_t>(bucket_items_[k])]);
      if (t >= 0.0 && t <= limit) {
        blocked = true;
        return true;
      }
    }
    return s_exit * len >= limit;
  });
  return !blocked;
}

Pose2 World::move_footprint(const Pose2& from, double v, double w, double dt,
                            const std::vector<Eigen::Vector2d>& footprint, bool& blocked) const {
  const Pose2 whole = unicycle_step(from, v, w, dt);
  blocked = footprint_collides(whole, footprint);
  if (!blocked) return whole;
  const Pose2 turned{from.x, from.y, whole.theta};
  return footprint_collides(turned, footprint) ? from : turned;
}

namespace {

// True when segment s touches the polygon: crosses an edge, or lies wholly inside (a wall inside
// the footprint crosses no edge, so an endpoint is tested as well)
bool segment_touches_polygon(const Segment& s, const std::vector<Eigen::Vector2d>& poly) {
  if (point_in_polygon(s.a, poly)) return true;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if (segments_intersect({poly[j], poly[i]}, s)) return true;
  return false;
}

}  // namespace

template <class F>
bool World::touching_segments(const std::vector<Eigen::Vector2d>& poly, F&& touch) const {
  double xmin = std::numeric_limits<double>::infinity(), ymin = xmin, xmax = -xmin, ymax = -xmin;
  for (const Eigen::Vector2d& v : poly) {
    xmin = std::min(xmin, v.x());
    ymin = std::min(ymin, v.y());
    xmax = std::max(xmax, v.x());
    ymax = std::max(ymax, v.y());
  }
  auto bx = [&](double x) {
    return std::clamp(static_cast<int>(std::floor((x - bucket_x0_) / bucket_size_)), 0, buckets_x_ - 1);
  };
  auto by = [&](double y) {
    return std::clamp(static_cast<int>(std::floor((y - bucket_y0_) / bucket_size_)), 0, buckets_y_ - 1);
  };
  const int x0 = bx(xmin), x1 = bx(xmax), y0 = by(ymin), y1 = by(ymax);
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      const int b = iy * buckets_x_ + ix;
      for (int k = bucket_start_[b]; k < bucket_start_[b + 1]; ++k) {
        const Segment& s = segments_[bucket_items_[k]];
        if (std::max(s.a.x(), s.b.x()) < xmin || std::min(s.a.x(), s.b.x()) > xmax ||
            std::max(s.a.y(), s.b.y()) < ymin || std::min(s.a.y(), s.b.y()) > ymax)
          continue;
        if (segment_touches_polygon(s, poly) && touch(s)) return true;
      }
    }
  }
  return false;
}

bool World::footprint_collides(const Pose2& pose, const std::vector<Eigen::Vector2d>& footprint) const {
  thread_local std::vector<Eigen::Vector2d> poly;
  poly.resize(footprint.size());
  const Bounds& bounds = scenario_->bounds;
  for (std::size_t i = 0; i < footprint.size(); ++i) {
    poly[i] = pose.transform(footprint[i]);
    if (!bounds.contains(poly[i].x(), poly[i].y())) return true;
  }
  if (touching_segments(poly, [](const Segment&) { return true; })) return true;
  // a footprint wholly inside a solid polygon touches none of its edges
  for (const auto& solid : scenario_->polygons)
    if (solid.size() >= 3 && point_in_polygon(poly[0], solid)) return true;
  return false;
}

namespace {

// the point of s nearest p
Eigen::Vector2d nearest_on_segment(const Eigen::Vector2d& p, const Segment& s) {
  const Eigen::Vector2d d = s.b - s.a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - s.a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return s.a + t * d;
}

// the points of s inside or on the polygon nearest p: s's nearest point when it lies inside,
// else the crossings with the polygon's edges and the endpoints inside
void nearest_touch(const Eigen::Vector2d& p, const Segment& s, const std::vector<Eigen::Vector2d>& poly,
                   std::optional<Eigen::Vector2d>& best) {
  auto offer = [&](const Eigen::Vector2d& q) {
    if (!best || (q - p).squaredNorm() < (*best - p).squaredNorm()) best = q;
  };
  const Eigen::Vector2d q = nearest_on_segment(p, s);
  if (point_in_polygon(q, poly)) {
    offer(q);
    return;
  }
  for (const Eigen::Vector2d& e : {s.a, s.b})
    if (point_in_polygon(e, poly)) offer(e);
  const Eigen::Vector2d d = s.b - s.a;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d e = poly[i] - poly[j];
    const double den = d.x() * e.y() - d.y() * e.x();
    if (std::abs(den) < 1e-15) continue;
    const Eigen::Vector2d w = poly[j] - s.a;
    const double t = (w.x() * e.y() - w.y() * e.x()) / den, u = (w.x() * d.y() - w.y() * d.x()) / den;
    if (t >= 0.0 && t <= 1.0 && u >= 0.0 && u <= 1.0) offer(s.a + t * d);
  }
}

}  // namespace

std::optional<Eigen::Vector2d> World::contact_point(const Pose2& pose, const std::vector<Eigen::Vector2d>& footprint) const {
  std::vector<Eigen::Vector2d> poly(footprint.size());
  for (std::size_t i = 0; i < footprint.size(); ++i) poly[i] = pose.transform(footprint[i]);
  if (poly.size() < 3) return std::nullopt;
  const Eigen::Vector2d centre = pose.position();
  std::optional<Eigen::Vector2d> best;
  touching_segments(poly, [&](const Segment& s) {
    nearest_touch(centre, s, poly, best);
    return false;
  });
  for (const auto& solid : scenario_->polygons) {
    if (solid.size() < 3) continue;
    for (std::size_t i = 0, j = solid.size() - 1; i < solid.size(); j = i++) {
      const Segment edge{solid[j], solid[i]};
      if (segment_touches_polygon(edge, poly)) nearest_touch(centre, edge, poly, best);
    }
    if (!best && point_in_polygon(poly[0], solid)) best = poly[0];
  }
  if (!best) {
    // out of bounds: the vertex farthest out, moved back onto the bounds
    const Bounds& bounds = scenario_->bounds;
    for (const Eigen::Vector2d& v : poly)
      if (!bounds.contains(v.x(), v.y()))
        return Eigen::Vector2d(std::clamp(v.x(), bounds.xmin, bounds.xmax), std::clamp(v.y(), bounds.ymin, bounds.ymax));
  }
  return best;
}

double World::clearance(const Eigen::Vector2d& p) const {
  double best = std::numeric_limits<double>::infinity();
  if (segments_.empty()) return best;
  const int cx = static_cast<int>(std::floor((p.x() - bucket_x0_) / bucket_size_));
  const int cy = static_cast<int>(std::floor((p.y() - bucket_y0_) / bucket_size_));
  if (cx < 0 || cy < 0 || cx >= buckets_x_ || cy >= buckets_y_) {
    for (const Segment& s : segments_) best = std::min(best, point_segment_distance(p, s));
    return best;
  }
  // rings of buckets around p's; after ring k every unvisited wall is >= k buckets away
  const int kmax = std::max({cx, cy, buckets_x_ - 1 - cx, buckets_y_ - 1 - cy});
  for (int k = 0; k <= kmax; ++k) {
    for (int iy = cy - k; iy <= cy + k; ++iy) {
      if (iy < 0 || iy >= buckets_y_) continue;
      const bool edge_row = iy == cy - k || iy == cy + k;
      for (int ix = cx - k; ix <= cx + k; ix += (edge_row || k == 0) ? 1 : 2 * k) {
        if (ix < 0 || ix >= buckets_x_) continue;
        const int b = iy * buckets_x_ + ix;
        for (int j = bucket_start_[b]; j < bucket_start_[b + 1]; ++j)
          best = std::min(best, point_segment_distance(p, segments_[bucket_items_[j]]));
      }
    }
    if (best <= k * bucket_size_) break;
  }
  return best;
}

std::vector<std::uint8_t> World::reachable_free(const std::vector<Pose2>& from) const {
  const GridGeometry& g = geometry_;
  const Bounds& bounds = scenario_->bounds;
  std::vector<std::uint8_t> reach(g.size(), 0);
  // free = not a truth wall and centre inside the scenario bounds (robots cannot leave them)
  auto free_cell = [&](int ix, int iy) {
    if (!g.in_bounds(ix, iy) || occupied_[g.index(ix, iy)]) return false;
    const Eigen::Vector2d c = g.cell_center(ix, iy);
    return bounds.contains(c.x(), c.y());
  };
  std::vector<int> queue;
  for (const Pose2& p : from) {
    const int ix = g.world_to_cell_x(p.x), iy = g.world_to_cell_y(p.y);
    if (!free_cell(ix, iy) || reach[g.index(ix, iy)]) continue;
    reach[g.index(ix, iy)] = 1;
    queue.push_back(g.index(ix, iy));
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int ix = g.cell_x(queue[head]), iy = g.cell_y(queue[head]);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx | dy) == 0 || !free_cell(ix + dx, iy + dy)) continue;
        const int n = g.index(ix + dx, iy + dy);
        if (reach[n]) continue;
        reach[n] = 1;
        queue.push_back(n);
      }
    }
  }
  return reach;
}

std::vector<std::uint8_t> World::passable(double radius) const {
  const GridGeometry& g = geometry_;
  const Bounds& bounds = scenario_->bounds;
  std::vector<std::uint8_t> out(g.size(), 0);
  for (int i = 0; i < g.size(); ++i) {
    if (occupied_[i]) continue;
    const Eigen::Vector2d c = g.cell_center(i);
    // the bounds are walls too: robots cannot leave them (a centre outside is negative here)
    const double to_bounds = std::min({c.x() - bounds.xmin, bounds.xmax - c.x(), c.y() - bounds.ymin, bounds.ymax - c.y()});
    out[i] = to_bounds >= radius && !wall_within(c, radius);
  }
  return out;
}

std::vector<std::uint8_t> World::footprint_reachable(const std::vector<Pose2>& from, double radius) const {
  const GridGeometry& g = geometry_;
  const Bounds& bounds = scenario_->bounds;
  const std::vector<std::uint8_t> pass = passable(radius);
  std::vector<std::uint8_t> centre(g.size(), 0);  // cells the robot's centre can get to
  std::vector<int> queue;
  const double r_cells = radius / g.resolution;
  for (const Pose2& p : from) {
    const int px = g.world_to_cell_x(p.x), py = g.world_to_cell_y(p.y);
    // the pose's cell, else the nearest passable one within 2 radius (a fixed start near a wall)
    int seed = -1;
    double best = std::numeric_limits<double>::infinity();
    const int reach = static_cast<int>(std::ceil(2.0 * r_cells));
    for (int y = py - reach; y <= py + reach; ++y)
      for (int x = px - reach; x <= px + reach; ++x) {
        if (!g.in_bounds(x, y) || !pass[g.index(x, y)]) continue;
        const double d2 = static_cast<double>((x - px) * (x - px) + (y - py) * (y - py));
        if (d2 < best && d2 <= 4.0 * r_cells * r_cells) {
          best = d2;
          seed = g.index(x, y);
        }
      }
    if (seed < 0 || centre[seed]) continue;
    centre[seed] = 1;
    queue.push_back(seed);
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int ix = g.cell_x(queue[head]), iy = g.cell_y(queue[head]);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!g.in_bounds(ix + dx, iy + dy)) continue;
        const int n = g.index(ix + dx, iy + dy);
        if (!pass[n] || centre[n]) continue;
        centre[n] = 1;
        queue.push_back(n);
      }
  }
  // grown by the radius: the free cells the robot's body and its clearance sweep
  std::vector<std::uint8_t> out(g.size(), 0);
  // (0.3 / 0.1 is 2.9999999999999996: a hair of slack keeps the third ring of cells)
  const int grow = static_cast<int>(std::floor(r_cells + 1e-9));
  const double grow2 = r_cells * r_cells + 1e-6;
  for (const int c : queue) {
    const int cx = g.cell_x(c), cy = g.cell_y(c);
    for (int y = cy - grow; y <= cy + grow; ++y)
      for (int x = cx - grow; x <= cx + grow; ++x) {
        if (!g.in_bounds(x, y) || static_cast<double>((x - cx) * (x - cx) + (y - cy) * (y - cy)) > grow2) continue;
        const int i = g.index(x, y);
        if (occupied_[i]) continue;
        const Eigen::Vector2d at = g.cell_center(i);
        if (bounds.contains(at.x(), at.y())) out[i] = 1;
      }
  }
  return out;
}

bool World::wall_within(const Eigen::Vector2d& p, double radius) const {
  if (segments_.empty()) return false;
  // only the buckets the disc overlaps can hold a wall that near
  const int x0 = std::max(0, static_cast<int>(std::floor((p.x() - radius - bucket_x0_) / bucket_size_)));
  const int y0 = std::max(0, static_cast<int>(std::floor((p.y() - radius - bucket_y0_) / bucket_size_)));
  const int x1 = std::min(buckets_x_ - 1, static_cast<int>(std::floor((p.x() + radius - bucket_x0_) / bucket_size_)));
  const int y1 = std::min(buckets_y_ - 1, static_cast<int>(std::floor((p.y() + radius - bucket_y0_) / bucket_size_)));
  if (x0 > x1 || y0 > y1) return clearance(p) < radius;  // p outside the index: the full search
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const int b = iy * buckets_x_ + ix;
      for (int j = bucket_start_[b]; j < bucket_start_[b + 1]; ++j)
        if (point_segment_distance(p, segments_[bucket_items_[j]]) < radius) return true;
    }
  return false;
}

void World::landmarks_near(const Eigen::Vector2d& p, double radius, std::vector<int>& out) const {
  out.clear();
  const auto& lms = scenario_->landmarks;
  if (lms.empty()) return;
  auto bx = [&](double x) {
    return std::clamp(static_cast<int>(std::floor((x - landmark_x0_) / kLandmarkBucketSize)), 0, landmark_buckets_x_ - 1);
  };
  auto by = [&](double y) {
    return std::clamp(static_cast<int>(std::floor((y - landmark_y0_) / kLandmarkBucketSize)), 0, landmark_buckets_y_ - 1);
  };
  const double r2 = radius * radius;
  const int x0 = bx(p.x() - radius), x1 = bx(p.x() + radius), y0 = by(p.y() - radius), y1 = by(p.y() + radius);
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      const int b = iy * landmark_buckets_x_ + ix;
      for (int k = landmark_bucket_start_[b]; k < landmark_bucket_start_[b + 1]; ++k) {
        const int i = landmark_bucket_items_[k];
        if ((lms[i].position.head<2>() - p).squaredNorm() <= r2) out.push_back(i);
      }
    }
  }
  std::sort(out.begin(), out.end());
}

}  // namespace explora

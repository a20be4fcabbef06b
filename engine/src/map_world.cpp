// Occupancy map -> walls and landmarks (map_world.h).
#include "map_world.h"

#include <algorithm>
#include <cmath>

#include "explora/rng.h"

namespace explora {

Bounds map_extent(const OccupancyMap& map) {
  const GridGeometry& g = map.geometry;
  return {g.origin_x, g.origin_y, g.origin_x + g.width * g.resolution, g.origin_y + g.height * g.resolution};
}

OccupancyMap crop_map(const OccupancyMap& map, const Bounds& region) {
  const GridGeometry& g = map.geometry;
  // cells whose interior overlaps the region; the small tolerance keeps a region drawn on cell
  // edges from picking up a sliver row
  constexpr double kEdge = 1e-9;
  const int x0 = std::max(0, static_cast<int>(std::floor((region.xmin - g.origin_x) / g.resolution + kEdge)));
  const int y0 = std::max(0, static_cast<int>(std::floor((region.ymin - g.origin_y) / g.resolution + kEdge)));
  const int x1 = std::min(g.width, static_cast<int>(std::ceil((region.xmax - g.origin_x) / g.resolution - kEdge)));
  const int y1 = std::min(g.height, static_cast<int>(std::ceil((region.ymax - g.origin_y) / g.resolution - kEdge)));
  OccupancyMap out = map;
  out.cells.clear();
  out.geometry.origin_x = g.origin_x + x0 * g.resolution;
  out.geometry.origin_y = g.origin_y + y0 * g.resolution;
  out.geometry.width = std::max(0, x1 - x0);
  out.geometry.height = std::max(0, y1 - y0);
  out.cells.reserve(out.geometry.size());
  for (int iy = y0; iy < y0 + out.geometry.height; ++iy)
    for (int ix = x0; ix < x0 + out.geometry.width; ++ix) out.cells.push_back(map.at(ix, iy));
  return out;
}

std::vector<Segment> map_boundary_walls(const OccupancyMap& map) {
  const GridGeometry& g = map.geometry;
  std::vector<Segment> walls;
  auto x_at = [&](int ix) { return g.origin_x + ix * g.resolution; };
  auto y_at = [&](int iy) { return g.origin_y + iy * g.resolution; };
  // horizontal faces: the line y = y_at(iy) between rows iy-1 and iy
  for (int iy = 0; iy <= g.height; ++iy) {
    int run = -1;
    for (int ix = 0; ix <= g.width; ++ix) {
      const bool face = ix < g.width && map.is_free(ix, iy - 1) != map.is_free(ix, iy);
      if (face && run < 0) run = ix;
      if (!face && run >= 0) {
        walls.push_back({{x_at(run), y_at(iy)}, {x_at(ix), y_at(iy)}});
        run = -1;
      }
    }
  }
  // vertical faces: the line x = x_at(ix) between columns ix-1 and ix
  for (int ix = 0; ix <= g.width; ++ix) {
    int run = -1;
    for (int iy = 0; iy <= g.height; ++iy) {
      const bool face = iy < g.height && map.is_free(ix - 1, iy) != map.is_free(ix, iy);
      if (face && run < 0) run = iy;
      if (!face && run >= 0) {
        walls.push_back({{x_at(ix), y_at(run)}, {x_at(ix), y_at(iy)}});
        run = -1;
      }
    }
  }
  return walls;
}

std::vector<Landmark> map_boundary_landmarks(const OccupancyMap& map, double spacing, double height, double jitter,
                                             std::uint64_t seed, int first_id) {
  const GridGeometry& g = map.geometry;
  auto occupied = [&](int ix, int iy) { return g.in_bounds(ix, iy) && map.at(ix, iy) > 0; };
  // accepted landmarks hashed by `spacing`-sized buckets: the 3x3 around a candidate holds every
  // landmark closer than spacing
  const int bw = std::max(1, static_cast<int>(std::ceil(g.width * g.resolution / spacing)) + 1);
  const int bh = std::max(1, static_cast<int>(std::ceil(g.height * g.resolution / spacing)) + 1);
  std::vector<std::vector<Eigen::Vector2d>> buckets(static_cast<std::size_t>(bw) * bh);
  Rng rng = Rng::stream(seed, StreamKind::kLandmarks, 0);
  std::vector<Landmark> out;
  const double s2 = spacing * spacing;
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      if (!map.is_free(ix, iy)) continue;
      if (!occupied(ix - 1, iy) && !occupied(ix + 1, iy) && !occupied(ix, iy - 1) && !occupied(ix, iy + 1)) continue;
      const Eigen::Vector2d c = g.cell_center(ix, iy);
      const int bx = static_cast<int>((c.x() - g.origin_x) / spacing), by = static_cast<int>((c.y() - g.origin_y) / spacing);
      bool near = false;
      for (int dy = -1; dy <= 1 && !near; ++dy) {
        for (int dx = -1; dx <= 1 && !near; ++dx) {
          if (bx + dx < 0 || by + dy < 0 || bx + dx >= bw || by + dy >= bh) continue;
          for (const Eigen::Vector2d& p : buckets[static_cast<std::size_t>(by + dy) * bw + bx + dx]) {
            if ((p - c).squaredNorm() < s2) {
              near = true;
              break;
            }
          }
        }
      }
      if (near) continue;
      buckets[static_cast<std::size_t>(by) * bw + bx].push_back(c);
      // two draws per landmark whatever the jitter, so the stream layout does not depend on it
      const double jx = rng.uniform(-jitter, jitter), jy = rng.uniform(-jitter, jitter);
      Eigen::Vector2d p = c + Eigen::Vector2d(jx, jy);
      if (!map.is_free(g.world_to_cell_x(p.x()), g.world_to_cell_y(p.y()))) p = c;
      out.push_back({first_id + static_cast<int>(out.size()), Eigen::Vector3d(p.x(), p.y(), height)});
    }
  }
  return out;
}

}  // namespace explora

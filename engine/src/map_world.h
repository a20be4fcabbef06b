// Turning an occupancy map into a simulator world: wall segments along the faces between free
// and non-free cells, landmarks along the occupied boundaries, cropping to a region.
#pragma once

#include <cstdint>
#include <vector>

#include "explora/geometry.h"
#include "explora/ros_map.h"
#include "explora/scenario.h"

namespace explora {

/// The cells of `map` that overlap `region`, as a smaller map; empty geometry when none do.
OccupancyMap crop_map(const OccupancyMap& map, const Bounds& region);

/// The world rectangle the map's cells cover.
Bounds map_extent(const OccupancyMap& map);

/// Axis-aligned segments on every cell face with a free cell on exactly one side (outside the
/// map counts as not free), merged into maximal runs. They seal the free space: robots and laser
/// beams stay inside it, unknown cells included among the walls.
std::vector<Segment> map_boundary_walls(const OccupancyMap& map);

/// Landmarks at the centres of free cells that touch an occupied cell (4-neighbours), thinned in
/// raster order so that no two lie closer than `spacing`, then moved by up to +-jitter in x and y
/// (kept in place when the move would leave free space). Ids start at first_id.
std::vector<Landmark> map_boundary_landmarks(const OccupancyMap& map, double spacing, double height, double jitter,
                                             std::uint64_t seed, int first_id);

}  // namespace explora

// ROS map_server occupancy maps: a `map.yaml` descriptor plus a PGM or PNG image (docs/maps.md).
// Reading follows map_server's rules (negate, thresholds, trinary and scale modes); writing
// follows map_saver's (binary PGM P5, free 254, occupied 0, unknown 205, rows top-down).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "explora/grid_geometry.h"

namespace explora {

/// Cell values of an occupancy map, as in nav_msgs/OccupancyGrid's trinary output.
inline constexpr std::int8_t kMapFree = 0;
inline constexpr std::int8_t kMapOccupied = 100;
inline constexpr std::int8_t kMapUnknown = -1;

/// An occupancy map in the world frame: cell (0, 0) is the lower-left one (the image's bottom
/// row), so `geometry` indexes it like any other explora raster.
struct OccupancyMap {
  GridGeometry geometry;
  std::vector<std::int8_t> cells;  // kMapFree, kMapOccupied, kMapUnknown (scale mode: 1..99 too)
  double origin_yaw = 0.0;         // rad, from the yaml; ignored for placement, as most ROS tools do
  std::string yaml_path;           // file it came from
  std::string image_path;          // resolved image file
  std::string digest;              // 16 hex digits, FNV-1a over the yaml and image bytes

  std::int8_t at(int ix, int iy) const { return cells[geometry.index(ix, iy)]; }
  /// True where a simulated robot may be: the map says free.
  bool is_free(int ix, int iy) const { return geometry.in_bounds(ix, iy) && at(ix, iy) == kMapFree; }
};

/// A grey image, row 0 at the top, one 8-bit value per pixel; `alpha` is empty for opaque images.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> value;  // mean of the colour channels (and of alpha in trinary mode)
  std::vector<std::uint8_t> alpha;
};

/// Reads a PGM (P2 or P5, maxval <= 255 or 16-bit scaled down) or PNG. `average_alpha` puts alpha
/// into the channel mean as map_server's trinary mode does. Throws InputError naming the file.
GrayImage read_gray_image(const std::string& path, bool average_alpha);

/// Loads map.yaml and its image. Throws InputError naming file, line, column, key, value, rule.
OccupancyMap load_ros_map(const std::string& yaml_path);

/// Writes `<stem>.yaml` and `<stem>.pgm` in map_saver's convention. cells are in the world frame
/// (row 0 = bottom). Values: kMapFree, kMapOccupied, anything else unknown.
void save_ros_map(const std::string& yaml_path, const GridGeometry& geometry, const std::vector<std::int8_t>& cells);

}  // namespace explora

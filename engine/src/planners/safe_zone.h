// The expected safe zone (ESZ) of a cell and its gateways (reference 2.7): Bresenham rays from
// the cell to the border of the (2R+1)^2 square; a cell is in the zone when a ray reaches it
// within radius R before any blocked cell, blocked = within `dilation` cells (Euclidean) of an
// occupied cell. Unknown cells do not block. With dilation 0 it is the visible region of
// visible_utility.h less the occupied cells that stop the rays. Gateways are the cells of the
// zone's border that are free and unblocked with all four neighbours free and unblocked: the
// openings from the zone into the known space beyond it.
#pragma once

#include <cstdint>
#include <vector>

#include "explora/occupancy_grid.h"

namespace explora {

class SafeZone {
 public:
  /// Computes the zone of `center` (a cell index). Cells within dilation + 1 of the centre are
  /// blocked only by occupied cells, so a robot whose estimate sits near a wall keeps a zone.
  void compute(const OccupancyGrid& grid, int center, int radius_cells, int dilation_cells);
  /// The zone's cells, the centre first, then in ray order (deterministic).
  const std::vector<int>& cells() const { return cells_; }
  bool contains(int cell) const { return stamp_[static_cast<std::size_t>(cell)] == generation_; }
  /// Border cells of the zone that are gateways, in the order of cells().
  void gateways(const OccupancyGrid& grid, std::vector<int>& out) const;

 private:
  bool blocked(int x, int y) const;  // inside the square around the centre (plus 1), else true
  void cast(const OccupancyGrid& grid, int tx, int ty);

  int cx_ = 0, cy_ = 0, r_ = 0, side_ = 0;  // the blocked_ square is side_^2, from (cx_-r_-1, cy_-r_-1)
  std::vector<int> cells_;
  std::vector<std::uint8_t> blocked_;
  std::vector<std::uint32_t> stamp_;  // stamp_[cell] == generation_: in the zone
  std::uint32_t generation_ = 0;
};

/// Groups cells into 8-connected clusters of at least min_size cells; each cluster's cells in
/// depth-first order from its first cell in `cells` order; its middle element is its
/// representative. Reuses `scratch` (grid-sized) between calls.
struct CellCluster {
  std::vector<int> cells;
  int representative = -1;
};
std::vector<CellCluster> cluster_cells(const GridGeometry& geometry, const std::vector<int>& cells, int min_size,
                                       std::vector<std::uint32_t>& scratch, std::uint32_t& generation);

}  // namespace explora

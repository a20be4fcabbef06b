// Frontiers (reference 1.6 / 2.0): free cells with an unknown cell and no occupied cell in their
// 3x3 neighbourhood, grouped into 8-connected clusters with a minimum size.
#pragma once

#include <vector>

#include "explora/occupancy_grid.h"

namespace explora {

struct FrontierCluster {
  std::vector<int> cells;  // cell indices in depth-first visiting order
  int representative = -1; // the middle element of the visiting order (the cluster's goal cell)
};

/// Every frontier cell of the grid, in increasing index order.
std::vector<int> find_frontier_cells(const OccupancyGrid& grid);
/// The same over stored CellState bytes (a recorded grid snapshot).
std::vector<int> find_frontier_cells(const GridGeometry& geometry, const std::vector<std::uint8_t>& states);

/// Groups frontier cells into 8-connected clusters of at least min_size cells, ordered by their
/// smallest cell index (deterministic).
std::vector<FrontierCluster> cluster_frontiers(const OccupancyGrid& grid, const std::vector<int>& cells,
                                               int min_size);

}  // namespace explora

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

/// Places no robot should be sent to again: goals reached while still frontiers (chosen again,
/// they would be chosen for ever) and goals given up for want of progress. A place takes the
/// frontier cells within its radius out of the frontier before clustering, never a whole
/// cluster: the rest of a long frontier keeps being a target, with a goal cell of its own. (Until
/// 2026-12-20 a cluster went when its goal cell lay near a blacklisted place; a start cell, reached
/// at once while the unknown lay in the laser's blind sector behind the robot, took a whole
/// room's frontier with it and ended trials `done` with 10 % of a two-room world unseen.)
class FrontierBlacklist {
 public:
  /// Blacklists the cells within radius_cells (Euclidean, in cells) of cell.
  void add(const GridGeometry& geometry, int cell, double radius_cells);
  bool empty() const { return places_ == 0; }
  int places() const { return places_; }
  bool contains(int cell) const { return !mask_.empty() && mask_[static_cast<std::size_t>(cell)] != 0; }
  /// Removes the blacklisted cells from cells (keeping their order).
  void remove_from(std::vector<int>& cells) const;

 private:
  std::vector<std::uint8_t> mask_;
  int places_ = 0;
};

}  // namespace explora

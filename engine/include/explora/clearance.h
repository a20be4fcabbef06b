// The planner's half of "reachable" (issue 18): a cell whose centre lies nearer than the robot's
// passage radius to the centre of an occupied cell is cramped. A robot is planned into cramped
// cells only to leave them, so the planner reaches what World::footprint_reachable counts: the
// free space a footprint with its clearance can get to.
#pragma once

#include <cstdint>
#include <vector>

#include "explora/frontier.h"
#include "explora/occupancy_grid.h"

namespace explora {

/// cramped[c] = 1 where an occupied cell's centre lies nearer than radius (m) to cell c's
/// centre (cells outside the grid do not count); all 0 when radius <= 0. `cramped` is resized.
void find_cramped_cells(const OccupancyGrid& grid, double radius, std::vector<std::uint8_t>& cramped);

/// find_cramped_cells again for the cells whose disc holds a cell of `changed` only; `cramped`
/// holds one value per cell already. For consumers that follow the grid's changes.
void update_cramped_cells(const OccupancyGrid& grid, double radius, const CellRect& changed,
                          std::vector<std::uint8_t>& cramped);

/// Whether one cell is cramped for radius (m), as find_cramped_cells says.
bool is_cramped(const OccupancyGrid& grid, int cell, double radius);

/// Moves each cluster's goal cell (representative) that is cramped for radius (m) to a free cell
/// that is not: the nearest within max_shift_cells (Euclidean, in cells) of it, reached through
/// free cells (ties: the smaller index); else the cluster's own cell nearest it in visiting order
/// that is not cramped; else the nearest such within max_shift_cells of the cluster's other cells,
/// taken in that order. A goal with none stays. The planners blacklist a goal reached with a radius
/// of at least max_shift_cells, which takes a frontier cell with it, so that a moved goal is not
/// chosen for ever. Nothing moves when radius <= 0.
void move_goals_out_of_cramped(const OccupancyGrid& grid, double radius, double max_shift_cells,
                               std::vector<FrontierCluster>& clusters);

}  // namespace explora

// Which bumper contacts to hand back to the laser where a team would end `done` (issue 18, item
// 2; grid.release_contacts). A contact is drawn at the estimated pose, so one drawn a cell off can
// narrow a doorway below the footprint's passage and seal the room the team stands in, while the
// laser sees the door open. But the laser's grid drifts too: late in a trial the marks along a
// wall are often what keeps it closed where the laser drew it a cell off, and releasing every
// disputed mark sent whole teams across a floor to bump into them again (docs/strategies.md
// measures it). So only the marks beside a region they cut the robots off from are released, and
// only where that region is large against what the robots reach: a seal early on, not a pocket.
#pragma once

#include <vector>

#include "explora/cost_map.h"
#include "explora/geometry.h"
#include "explora/occupancy_grid.h"

namespace explora {

/// Of `disputed` (OccupancyGrid::contacts_read_free()), the cells to release: those within
/// `clearance` (m) plus one cell of a connected region (4-neighbours) of free cells that some robot
/// reaches with the disputed marks released and no robot reaches with them, where the region's
/// cells beyond that distance of every disputed mark hold a frontier cell (the planners',
/// explora/frontier.h) and number at least min_share times the free cells the robots reach with
/// the marks. Paths follow the planners' rules (CostMap with `clearance` as its passage radius,
/// `path_cost`). Increasing order; empty: none.
std::vector<int> contacts_hiding_frontiers(const OccupancyGrid& grid, const std::vector<int>& disputed,
                                           const std::vector<Pose2>& robots, double clearance,
                                           const PathCostConfig& path_cost, double min_share);

}  // namespace explora

// The memory estimate of a trial, from the sizes its arrays will have (docs/reliability.md).
#include "explora/memory_budget.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <string>
#include <thread>

#include "explora/config.h"
#include "explora/error.h"
#include "explora/scenario.h"
#include "explora/slam.h"
#include "explora/world.h"

namespace explora {
namespace {

constexpr double kMiB = 1024.0 * 1024.0;
// bytes per raster cell: truth raster 1, occupancy grid 10 (log-odds 4, counts 2, state, percent,
// scan and change marks), explored bookkeeping 2, and two planner cost maps of 24 each (cost 8,
// parent 4, penalty 4, two summed-area tables 8)
constexpr double kBytesPerCell = 1 + 10 + 2 + 2 * 24;
// each thread of a trial beyond the first: its scan marks 1, and a search's own arrays where the
// robots choose at once (cost 8, parent 4, settling bucket 8, fill mark 1) and the visible-region
// stamps of cost-utility and integrated (4)
constexpr double kBytesPerCellAndThread = 1 + 8 + 4 + 8 + 1 + 4;
// grid.anchoring "landmarks" (anchored_submaps.h): the submaps' sum and cover 8 and a redraw mark
// 1 per cell, each robot's open submap 2, and the closed submaps' boxes, 2 bytes a cell in each:
// 16 boxes over a cell (whole trials on `blocks` end with 9.5 with 1 robot and 12 with 5)
constexpr double kAnchoredBytesPerCell = 8 + 1 + 2 * 16;
constexpr double kAnchoredBytesPerCellAndRobot = 2;
// and with grid.control_grid "plain" a second occupancy grid (as above) for the controller
constexpr double kControlGridBytesPerCell = 10;
// and with grid.control_obstacles kept or recent the planner's grid beside it (planning_grid.h): a copy
// of the team's grid 10, the last hit's time 4 and an overlay mark 1 per cell
constexpr double kPlanningGridBytesPerCell = 10 + 4 + 1;

}  // namespace

void ResourceLimits::validate() const {
  if (!std::isfinite(memory_budget_mb) || memory_budget_mb <= 0)
    throw InputError({"limits", 0, 0}, "memory_budget_mb", fmt::format("{}", memory_budget_mb),
                     "must be a positive number of MiB");
  if (threads < 0)
    throw InputError({"limits", 0, 0}, "threads", std::to_string(threads), "must be 0 (one per core) or more");
}

int ResourceLimits::thread_count() const {
  return threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

std::string MemoryEstimate::describe(double resolution) const {
  return fmt::format("grid {:.0f} x {:.0f} cells at {} m{}: {:.1f} MiB; ray-casting index: {:.1f} MiB; {}: {:.1f} MiB",
                     grid_width, grid_height, resolution, threads > 1 ? fmt::format(" for {} threads", threads) : "",
                     grid_bytes / kMiB, index_bytes / kMiB, slam_what, slam_bytes / kMiB);
}

MemoryEstimate estimate_trial_memory(const Scenario& scenario, const TrialConfig& config, int threads) {
  MemoryEstimate e;
  const double res = config.grid.resolution, margin = config.grid.margin;
  // as GridGeometry::covering, in doubles
  e.grid_width = std::max(1.0, std::ceil((scenario.bounds.width() + 2 * margin) / res));
  e.grid_height = std::max(1.0, std::ceil((scenario.bounds.height() + 2 * margin) / res));
  e.grid_cells = e.grid_width * e.grid_height;
  e.threads = std::max(1, threads);
  e.grid_bytes = e.grid_cells * (kBytesPerCell + kBytesPerCellAndThread * std::max(0, threads - 1));
  // the built-in back ends that report no observed landmarks keep the plain grid (a registered one
  // is counted as if it anchored)
  if (config.grid.anchors_submaps() && config.slam.backend != "none" && config.slam.backend != "pf")
    e.grid_bytes += e.grid_cells * (kAnchoredBytesPerCell + kAnchoredBytesPerCellAndRobot * config.robots +
                                    (config.grid.control_grid == "plain" ? kControlGridBytesPerCell : 0.0) +
                                    (config.grid.plans_with_control_obstacles() ? kPlanningGridBytesPerCell : 0.0));

  // the ray-casting buckets span the bounds, every wall and every landmark
  const Bounds extent = scenario.extent();
  // (the walls' buckets at their smallest side, an upper bound)
  auto buckets = [&](double side) { return std::ceil(extent.width() / side + 1) * std::ceil(extent.height() / side + 1); };
  e.index_bytes = 4 * (buckets(World::kMinBucketSize) + buckets(World::kLandmarkBucketSize));  // CSR offsets of walls and of landmarks

  // the back end's own estimate, registered beside it (engine/src/slam/*.cpp)
  const SlamMemory slam = slam_memory_estimate(config, static_cast<double>(scenario.landmarks.size()));
  e.slam_bytes = slam.bytes;
  e.slam_what = slam.what;
  return e;
}

void check_memory_budget(const Scenario& scenario, const TrialConfig& config, const ResourceLimits& limits) {
  limits.validate();
  const MemoryEstimate e = estimate_trial_memory(scenario, config, limits.thread_count());
  if (!(e.total_bytes() <= limits.memory_budget_mb * kMiB))  // also refuses a NaN estimate
    throw InputError({scenario.source_path, 0, 0}, "memory_budget_mb", fmt::format("{}", limits.memory_budget_mb),
                     fmt::format("the trial would need about {:.0f} MiB ({}), more than this budget of MiB; "
                                 "raise it with --memory-budget or coarsen grid.resolution",
                                 e.total_bytes() / kMiB, e.describe(config.grid.resolution)));
}

}  // namespace explora

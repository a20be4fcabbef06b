// Whether places closed to paths cut a robot off from where it started: the test that reopens a
// stalled passage closed for good (explora/stalled_passages.h) on a robot's only way back. A robot
// got where it is from its start, so a closure that leaves it no path home shuts it in with the
// frontiers beyond, and the team would end `done` with them unseen. Asked from where the robot
// stands when it finds no target, with the planner's own rules (CostMap): just after a stall, a
// robot half a metre from a door still reaches through its cramped edge cells (a search may enter
// those near its start), and is shut in only once it has backed off.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "explora/cost_map.h"
#include "explora/planner.h"
#include "explora/stalled_passages.h"

namespace explora {

class StartReachability {
 public:
  /// radius (m): the cells within it of a start that count as reaching it (its cell may have been
  /// marked occupied since, by a teammate parked there); clearance (m): the cost map's.
  StartReachability(double radius, double clearance, const PathCostConfig& path_cost);

  /// Remembers each robot's estimated position as its start, on the first call only.
  void remember_starts(const TeamView& view);
  /// Whether `robot`, which reaches its start in view's grid with no cell closed, reaches it no
  /// more with the cells of `closed` (one byte per cell) closed. A robot that starts its search
  /// inside a closed cell is never cut off (CostMap::set_closed).
  bool cuts_off(const TeamView& view, int robot, const std::vector<std::uint8_t>& closed);
  /// For `robot`, which found no target: reopens the places of `stalls` closed for good that cut
  /// it off from its start (StalledPassages::reopen_cutting_off), with a PASSAGES_REOPENED event.
  /// Asked again only once the robot stands in another cell or a place closed for good has come
  /// or gone (a robot waiting for its teammates stands still: one search, not one a period).
  /// Returns whether any place reopened: the robot waits for it.
  bool reopen_what_shuts_in(StalledPassages& stalls, const TeamView& view, int robot, std::vector<Event>& events);
  /// When the team ends: why it is `stuck` rather than done (a robot the places of `stalls`
  /// closed for good cut off from its start, which without them would reach a cell marked in
  /// `frontier`, one byte per cell), or empty when none is.
  std::string shut_in_reason(const StalledPassages& stalls, const TeamView& view, const std::vector<std::uint8_t>& frontier);

 private:
  bool reaches_start(const TeamView& view, int robot, const std::vector<std::uint8_t>* closed);
  /// Whether the search from `robot`'s cell settles a cell marked in `targets`.
  bool reaches(const TeamView& view, int robot, const std::vector<std::uint8_t>& targets, const std::vector<std::uint8_t>* closed);

  double radius_;
  PathCostConfig path_cost_;
  std::vector<Eigen::Vector2d> starts_;
  CostMap map_;
  std::vector<std::uint8_t> targets_;
  struct Asked {
    int cell = -1;
    int generation = -1;
  };
  std::vector<Asked> asked_;  // per robot, where and for which places it was last asked
};

}  // namespace explora

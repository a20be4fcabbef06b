// Places where a robot made no progress (planner.close_stalled_passages): the cell of its path a
// passage radius and a cell ahead of it, what it could not get past (a door the grid's 10 cm
// cells show wider than it is, clutter the grid does not hold), closed with every cell within the
// passage radius to the team's paths (CostMap::set_closed) for a back-off that doubles at each
// failure there, and for good after the last try. A place closed for good that leaves a robot no
// path back to its start (it came that way, so the stall there was the robot's: clutter drawn at
// a drifted pose, a teammate in the way) reopens after the back-off its last try had, once, with
// as many tries again, each closing it for that same back-off: shut in, the robot would end the team's exploration `done` with the
// frontiers beyond the place unseen (2026-12-23: integrated, 3 robots, the whole Willow floor
// with the EKF, `done` at 46 % explored). Closed for good again, it is the team's to report as
// `stuck` (planners/start_reachability.h).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "explora/grid_geometry.h"

namespace explora {

class StalledPassages {
 public:
  /// passage_radius (m): of the closed disc and of "the same place"; backoff (s): the first
  /// closure; tries: failures at one place that close it for good.
  StalledPassages(double passage_radius, double backoff, int tries);

  /// A robot at `position` (m) following `path` (cells, start to goal) made no progress at
  /// `time` (s). Adds the place to `data` (stall, stall_tries, passage_closed or
  /// passage_closed_until_s); nothing for an empty path.
  void record(const GridGeometry& geometry, const std::vector<int>& path, const Eigen::Vector2d& position,
              double time, nlohmann::json& data);
  /// A try at the place of `cell` failed at `time` (s): what record() does once it has found the
  /// cell. Returns false, adding nothing, where that place is closed for good already.
  bool record_at(const GridGeometry& geometry, int cell, double time, nlohmann::json& data);
  /// The cells closed at `time`, one byte per cell, or nullptr when none is.
  const std::vector<std::uint8_t>* closed(const GridGeometry& geometry, double time);
  /// The earliest reopening after `time`, or a negative value when none is pending.
  double next_reopening(double time) const;
  /// Places closed for good.
  int closed_for_good() const;

  /// Whether closing the cells of `closed` (one byte per cell) to paths cuts a robot off from its start.
  using CutsOff = std::function<bool(const std::vector<std::uint8_t>& closed)>;
  /// Where the places closed for good cut a robot off (`cuts_off` of them all), reopens those not
  /// reopened before that do so alone, or all of those when none does alone (none when the places
  /// reopened before cut it off by themselves): each is closed until `time` plus the back-off of its
  /// last try, and gets as many tries again. Returns the places reopened, appended to `reopened` as
  /// {"at": [x, y] (m), "until_s": when it opens}.
  int reopen_cutting_off(const GridGeometry& geometry, double time, const CutsOff& cuts_off, nlohmann::json& reopened);
  /// Places reopened so by reopen_cutting_off, ever.
  int reopened() const { return reopened_; }
  /// The cells of the places closed for good, one byte per cell (all 0 when none is).
  std::vector<std::uint8_t> closed_for_good_cells(const GridGeometry& geometry) const;
  /// Changes whenever the set of places closed for good does.
  int generation() const { return generation_; }

 private:
  struct Stall {
    int cell = -1;
    int tries = 0;
    double until = 0.0;  // s; infinite once closed for good
    bool reopened = false;  // once, since it cut a robot off: its last try is the second round's
  };
  /// Sets the cells within the passage radius of `cell` in `mask`, listing the newly set ones.
  void close_disc(const GridGeometry& geometry, int cell, std::vector<std::uint8_t>& mask, std::vector<int>& set) const;

  double radius_;
  double backoff_;
  int tries_;
  std::vector<Stall> stalls_;
  std::vector<std::uint8_t> closed_;
  std::vector<int> closed_list_;  // the cells set in closed_, to clear them
  int reopened_ = 0;
  int generation_ = 0;
};

}  // namespace explora

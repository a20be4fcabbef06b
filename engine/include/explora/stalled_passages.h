// Places where a robot made no progress (planner.close_stalled_passages): the cell of its path a
// passage radius and a cell ahead of it, what it could not get past (a door the grid's 10 cm
// cells show wider than it is, clutter the grid does not hold), closed with every cell within the
// passage radius to the team's paths (CostMap::set_closed) for a back-off that doubles at each
// failure there, and for good after the last try.
#pragma once

#include <Eigen/Core>
#include <cstdint>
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
  /// The cells closed at `time`, one byte per cell, or nullptr when none is.
  const std::vector<std::uint8_t>* closed(const GridGeometry& geometry, double time);
  /// The earliest reopening after `time`, or a negative value when none is pending.
  double next_reopening(double time) const;
  /// Places closed for good.
  int closed_for_good() const;

 private:
  struct Stall {
    int cell = -1;
    int tries = 0;
    double until = 0.0;  // s; infinite once closed for good
  };
  double radius_;
  double backoff_;
  int tries_;
  std::vector<Stall> stalls_;
  std::vector<std::uint8_t> closed_;
  std::vector<int> closed_list_;  // the cells set in closed_, to clear them
};

}  // namespace explora

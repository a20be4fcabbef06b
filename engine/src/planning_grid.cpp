#include "planning_grid.h"

#include <cassert>
#include <cmath>

namespace explora {

PlanningGrid::PlanningGrid(const OccupancyGrid& team, double obstacle_time)
    : grid_(team),
      obstacle_time_(obstacle_time),
      synced_(team.stamp()),
      last_hit_(static_cast<std::size_t>(team.geometry().size()), 0.0f),
      overlaid_(static_cast<std::size_t>(team.geometry().size()), 0) {
  assert(obstacle_time > 0.0);
  grid_.take_changed();
}

void PlanningGrid::update(const OccupancyGrid& team, const OccupancyGrid& control,
                          const std::vector<std::vector<ScanCell>>& scans, const std::vector<int>& control_changed,
                          double time) {
  const GridGeometry& geo = team.geometry();
  // 1. what the team grid changed, outside the overlaid cells
  rects_.clear();
  if (!team.changes_since(synced_, rects_)) rects_.assign(1, CellRect{0, 0, geo.width - 1, geo.height - 1});
  if (!rects_.empty()) grid_.copy_cells(team, rects_, overlaid_);
  synced_ = team.stamp();

  // 2. overlaid cells that the control grid no longer shows occupied, or that no scan hit for obstacle_time
  restore_.clear();
  const auto release = [&](int cell) {
    overlaid_[static_cast<std::size_t>(cell)] = 0;
    --overlaid_count_;
    restore_.push_back(cell);
  };
  for (const int cell : control_changed)
    if (overlaid_[static_cast<std::size_t>(cell)] && control.state(cell) != CellState::kOccupied) release(cell);
  const double forget_before = time - obstacle_time_;
  while (!hits_.empty() && hits_.front().first <= forget_before) {
    const int cell = hits_.front().second;
    hits_.pop_front();
    if (overlaid_[static_cast<std::size_t>(cell)] && last_hit_[static_cast<std::size_t>(cell)] <= forget_before) release(cell);
  }

  // 3. this step's hits on cells the control grid shows occupied
  set_.clear();
  const auto stamp = static_cast<float>(time);
  const auto occupied = static_cast<float>(team.config().log_odds_max);
  for (const std::vector<ScanCell>& cells : scans)
    for (const ScanCell& sc : cells) {
      if (!sc.hit || control.state(sc.index) != CellState::kOccupied) continue;
      const auto c = static_cast<std::size_t>(sc.index);
      // ("kept": nothing to forget by time, so no queue)
      if (!std::isinf(obstacle_time_) && (last_hit_[c] != stamp || !overlaid_[c])) hits_.emplace_back(stamp, sc.index);
      last_hit_[c] = stamp;
      if (overlaid_[c]) continue;
      overlaid_[c] = 1;
      ++overlaid_count_;
      set_.push_back({sc.index, occupied, true});
    }
  if (!set_.empty()) grid_.assign(set_);

  // 4. the released cells take the team grid's value again (unless hit again just now)
  rects_.clear();
  for (const int cell : restore_)
    if (!overlaid_[static_cast<std::size_t>(cell)]) rects_.push_back(CellRect{geo.cell_x(cell), geo.cell_y(cell), geo.cell_x(cell), geo.cell_y(cell)});
  if (!rects_.empty()) grid_.copy_cells(team, rects_, overlaid_);
  grid_.take_changed();  // nobody counts its cells
}

}  // namespace explora

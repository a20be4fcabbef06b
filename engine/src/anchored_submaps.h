// The team's grid as the sum of landmark-anchored submaps (GridConfig::anchoring = "landmarks").
//
// A scan is drawn at the pose the filter estimates when it is taken; a later correction (a loop
// closure) moves the robot's estimate and the landmarks it saw, but not the walls it drew, so the
// grid drifts from the map the filter now holds. Here each robot's scans go into its open submap
// (a few metres of travel); a closed submap remembers where the landmarks its robot observed
// meanwhile were estimated when it closed, and is redrawn by the rigid motion that takes those
// positions to their current estimate whenever that moves its corners by half a cell or more. An
// anchor is where the filter put the landmark as the submap's last scan was drawn, weighted by the
// inverse of its variance then: a landmark seen once is mostly its own error, and its refinement
// must not drag the walls. A correction while a submap is open moves its later scans and not its
// earlier ones; closing it there as well was tried and made the maps worse (docs/slam.md).
//
// A submap holds its own clamped log-odds (fixed point, so that a redraw subtracts exactly what
// the last draw added); a cell of the grid is the clamped sum of the submaps drawn over it, and
// unknown where none is. Everything runs on the trial's thread in robot order: the same grid
// whatever the thread count.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "explora/geometry.h"
#include "explora/occupancy_grid.h"
#include "explora/slam.h"

namespace explora {

/// p -> R(angle) p + t in the plane.
struct Rigid2 {
  double c = 1.0, s = 0.0;  // cos and sin of the rotation
  double tx = 0.0, ty = 0.0;
  Eigen::Vector2d apply(const Eigen::Vector2d& p) const { return {c * p.x() - s * p.y() + tx, s * p.x() + c * p.y() + ty}; }
  Eigen::Vector2d inverse(const Eigen::Vector2d& q) const {
    const double x = q.x() - tx, y = q.y() - ty;
    return {c * x + s * y, -s * x + c * y};
  }
};

/// The rigid motion that best takes `from` to `to` (weighted least squares, pairs by index; no
/// weights: all 1): a rotation only where the points spread at least `min_spread` m (weighted RMS
/// about their centroid), else the mean shift; the identity for no points.
Rigid2 fit_rigid(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to, double min_spread,
                 const std::vector<double>& weights = {});

class AnchoredSubmaps {
 public:
  AnchoredSubmaps(const OccupancyGrid& grid, int robots);

  /// After the step's SLAM update, before its scans: a robot's open submap closes when the robot
  /// went submap_travel or turned submap_turn since it opened (one standing still keeps it open);
  /// closed submaps whose anchors moved are redrawn; each robot's observations of this step join
  /// its open submap. Returns the redraws.
  int update(const TeamEstimate& estimate, OccupancyGrid& grid);
  /// Robot r's scan cells of this step (traced at its estimated pose) into its open submap and `grid`.
  void add_scan(int robot, const std::vector<ScanCell>& cells, OccupancyGrid& grid);

  int submaps() const { return static_cast<int>(closed_.size()); }
  long redraws() const { return redraws_; }
  /// Bytes the submaps and the sums hold now.
  std::size_t memory_bytes() const;

 private:
  static constexpr std::int16_t kUntouched = INT16_MIN;
  struct Open {
    std::vector<std::int16_t> value;  // per grid cell, kUntouched where this submap saw nothing
    std::vector<int> touched;
    CellRect box;
    // the landmarks observed while open, each once: id, and its estimate and weight (the inverse
    // of its position variance) as the submap's last scan was drawn
    std::vector<int> landmarks;
    std::vector<Eigen::Vector2d> landmark_at;
    std::vector<double> landmark_weight;
    Pose2 last_pose;
    double travel = 0.0;  // m
    double turn = 0.0;    // rad
    bool started = false;
  };
  struct Closed {
    CellRect box;
    std::vector<std::int16_t> value;  // box.area(), row-major, kUntouched where it saw nothing
    std::vector<int> anchors;
    std::vector<Eigen::Vector2d> anchored_at;  // the anchors' estimates as its last scan was drawn
    std::vector<double> weights;
    Rigid2 drawn;                              // what it is drawn with now
  };

  void close(int robot);
  // the motion taking the anchors from `at` to their estimate now (those still exported)
  Rigid2 anchored_motion(const std::vector<int>& anchors, const std::vector<Eigen::Vector2d>& at,
                         const std::vector<double>& weights, const TeamEstimate& estimate);
  // how far apart a and b put the box's corners, m
  double corner_shift(const CellRect& box, const Rigid2& a, const Rigid2& b) const;
  std::array<Eigen::Vector2d, 4> corners(const CellRect& box) const;  // the box's outer corners, world m
  // the estimate's landmark of this id (index_of_id_ of this step), or null where it is not exported
  const LandmarkEstimate* exported(int id, const TeamEstimate& estimate) const;
  // adds (sign +1) or removes (-1) a closed submap drawn with `t`, noting the cells it changed
  void draw(const Closed& m, const Rigid2& t, int sign);
  void touch(int cell);
  void flush(OccupancyGrid& grid);

  GridGeometry geometry_;
  int hit_ = 0, miss_ = 0, min_ = 0, max_ = 0;  // log-odds in units of kScale
  std::vector<Open> open_;
  std::vector<Closed> closed_;
  std::vector<std::int32_t> sum_;    // per grid cell, the drawn submaps' log-odds
  std::vector<std::int32_t> cover_;  // per grid cell, how many drawn submaps saw it
  std::vector<int> dirty_;
  std::vector<std::uint8_t> dirty_mark_;
  std::vector<AssignedCell> assigned_;
  std::vector<int> index_of_id_;
  std::vector<Eigen::Vector2d> now_, from_;  // anchored_motion's
  std::vector<double> weights_;
  long redraws_ = 0;
};

}  // namespace explora

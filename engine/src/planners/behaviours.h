// The behaviour layer of the reactive strategies (reference 2.0 "Reactive layer", 2.3, 2.7): each
// behaviour is a sum of Gaussians exp(-d^2 / (2 sigma^2)) over its source cells (d in cells),
// negative for attractive behaviours, evaluated on the local window around the robot, min-max
// normalised over the window and added with its weight. The robot steers toward the weighted
// centroid of the 3x3 neighbourhood of the window's minimum; a centroid nearer the centre than
// the local-minimum threshold is a local minimum. steer_to in controller.cpp is the special
// case avoid obstacles + go to goal.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "explora/controller.h"
#include "explora/geometry.h"
#include "explora/grid_geometry.h"
#include "explora/occupancy_grid.h"

namespace explora {

struct BehaviourGain;

/// Where the behaviours point, in cells relative to the window centre.
struct Steering {
  Eigen::Vector2d direction = Eigen::Vector2d::Zero();
  bool local_minimum = false;
};

class BehaviourField {
 public:
  /// Starts a window of window_cells x window_cells (odd) centred on the cell holding `pose`.
  void reset(const GridGeometry& geometry, const Pose2& pose, int window_cells);
  int center_x() const { return rx_; }
  int center_y() const { return ry_; }
  int half() const { return half_; }

  /// Adds one behaviour over source cells (grid indices); repulsive when !attractive. A zero
  /// weight or no sources adds nothing. Separable: O(side x sources + side^2 x columns).
  void add_cells(const std::vector<int>& cells, double weight, double sigma_m, bool attractive);
  /// The same over world points (teammates, a goal). The smallest d^2 is factored out, so a
  /// single far point does not underflow (normalisation ignores the scale).
  void add_points(const std::vector<Eigen::Vector2d>& points, double weight, double sigma_m, bool attractive);
  void add(const std::vector<int>& cells, const BehaviourGain& gain, bool attractive);
  void add(const std::vector<Eigen::Vector2d>& points, const BehaviourGain& gain, bool attractive);

  /// The weighted sum's steering direction and local-minimum test (|direction|^2 < threshold).
  Steering steer(double local_minimum_cells2) const;
  /// The summed potential of window cell (i, j), i along x; for tests.
  double potential(int i, int j) const { return total_[static_cast<std::size_t>(j * side_ + i)]; }

 private:
  void accumulate(double weight);

  GridGeometry geometry_;
  int rx_ = 0, ry_ = 0, side_ = 0, half_ = 0;
  std::vector<double> total_;
  std::vector<double> field_;
  std::vector<double> rows_;   // side x columns: per window row, the column sums of Gaussians
  std::vector<double> table_;  // exp(-d^2 / (2 sigma^2)) by |d|
};

/// Occupied cells that a Gaussian of sigma_m can bring into the window: within half + ceil(3
/// sigma) cells (Chebyshev) of the window centre, as in steer_to. Appended to `out`.
void occupied_near_window(const OccupancyGrid& grid, int cx, int cy, int half, double sigma_m, std::vector<int>& out);

/// The unicycle command of a steering: toward the direction, or, on a local minimum, stopped
/// and turning toward `fallback` (a world direction; zero = stand still).
VelocityCommand command_for(const Steering& steering, const Pose2& pose, const Eigen::Vector2d& fallback,
                            const ControllerConfig& config, double v_max, double w_max);

/// Notices a robot that neither moves nor turns (pushing into a wall it does not see as a
/// minimum, or blocked by its footprint): stalled when its pose changed less than 0.1 m and
/// 0.2 rad over `window` seconds; and one that circles on a spot (a potential field can hold a
/// robot in loops a few decimetres wide for hours): stalled when it stayed within 0.5 m of one
/// place for 10 windows, however it turned. Beyond the reference, which has no such guard.
class StallWatch {
 public:
  /// Feeds the robot's estimated pose at time t (s); true when stalled (then re-armed).
  bool stalled(const Pose2& pose, double t, double window);
  /// Forgets the anchors: a robot told to stand (waiting) is not stalled when it moves on.
  void reset() { armed_ = place_armed_ = false; }

 private:
  bool armed_ = false;
  Pose2 anchor_;
  double anchor_time_ = 0.0;
  bool place_armed_ = false;
  Pose2 place_;
  double place_time_ = 0.0;
};

}  // namespace explora

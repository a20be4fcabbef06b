// Localisation state of a robot for the integrated behaviours (reference 2.7, "SLAM integration"):
// the dispersion of its pose estimate, a two-threshold hysteresis (badly localised above the high
// threshold, well localised again below the low one) and the map of precise poses, cells where a
// robot was well localised and can go back to.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "explora/grid_geometry.h"

namespace explora {

/// pi (3 sigma1)(3 sigma2) in m^2: the area of the 3-sigma ellipse of the (x, y) block of a pose
/// covariance, sigma1, sigma2 from its eigenvalues (negative ones count as 0). One formula for
/// every back end (the original tool gave the particle filter a length in m instead); 0 for the
/// zero covariance of the ground-truth back end, so such a robot is always well localised.
double pose_dispersion(const Eigen::Matrix3d& covariance);

/// Two-threshold rule: badly localised once dispersion > high, well localised once < low.
class LocalisationHysteresis {
 public:
  LocalisationHysteresis(double low, double high) : low_(low), high_(high) {}
  /// Feeds one dispersion (m^2); true when the state changed.
  bool update(double dispersion);
  bool badly_localised() const { return badly_; }

 private:
  double low_;
  double high_;
  bool badly_ = false;
};

/// Cells of a robot's precise poses (the original updatePPMap): the robot's cell is marked when
/// its dispersion is below the low threshold and unmarked otherwise, and above the high
/// threshold the clear_side x clear_side square around it is cleared.
class PrecisePoseMap {
 public:
  void reset(const GridGeometry& geometry);
  void update(int cell, double dispersion, double low, double high, int clear_side);
  bool precise(int cell) const { return mask_[static_cast<std::size_t>(cell)] != 0; }
  const std::vector<std::uint8_t>& mask() const { return mask_; }
  int count() const { return count_; }
  /// Precise cells inside [x0, x1] x [y0, y1] (clipped to the grid), in increasing index order.
  void cells_in(int x0, int y0, int x1, int y1, std::vector<int>& out) const;

 private:
  void set(int cell, bool on);

  GridGeometry geometry_;
  std::vector<std::uint8_t> mask_;
  int count_ = 0;
};

}  // namespace explora

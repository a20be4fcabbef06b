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
  double low() const { return low_; }
  double high() const { return high_; }

 private:
  double low_;
  double high_;
  bool badly_ = false;
};

/// The hysteresis with thresholds that grow when they keep a robot from exploring (beyond the
/// reference). An excursion runs from the moment the robot is well localised to the moment it is
/// badly localised again. One that taught the team's grid fewer than min_gain_cells known cells
/// says that the robot's dispersion reaches the high threshold before the robot reaches any
/// frontier: a single robot with an honest covariance would shuttle between its precise poses and
/// the same fringe for ever. Then both thresholds are multiplied by growth and the excursion goes
/// on, so that the thresholds end up at the dispersion that the building lets a robot keep.
class AdaptiveLocalisation {
 public:
  enum class Change { kNone, kBadly, kWell, kRaised };
  /// growth 1 keeps the reference's fixed thresholds.
  AdaptiveLocalisation(double low, double high, double growth, int min_gain_cells)
      : hysteresis_(low, high), growth_(growth), min_gain_cells_(min_gain_cells) {}
  /// Feeds one dispersion (m^2) and the grid's known cells at the same step.
  Change update(double dispersion, int known_cells);
  bool badly_localised() const { return hysteresis_.badly_localised(); }
  double low() const { return hysteresis_.low(); }
  double high() const { return hysteresis_.high(); }
  double scale() const { return scale_; }
  int last_excursion_gain() const { return last_gain_; }  ///< cells, of the excursion that just ended

 private:
  LocalisationHysteresis hysteresis_;
  double growth_;
  int min_gain_cells_;
  double scale_ = 1.0;
  int excursion_start_ = -1;  // known cells when the current excursion began; -1 before the first step
  int last_gain_ = 0;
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

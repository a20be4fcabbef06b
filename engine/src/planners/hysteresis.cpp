#include "planners/hysteresis.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "explora/geometry.h"

namespace explora {

double pose_dispersion(const Eigen::Matrix3d& covariance) {
  const Eigen::Matrix2d xy = 0.5 * (covariance.topLeftCorner<2, 2>() + covariance.topLeftCorner<2, 2>().transpose());
  const Eigen::Vector2d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(xy, Eigen::EigenvaluesOnly).eigenvalues();
  const double s1 = std::sqrt(std::max(0.0, ev(0))), s2 = std::sqrt(std::max(0.0, ev(1)));
  return kPi * (3.0 * s1) * (3.0 * s2);
}

bool LocalisationHysteresis::update(double dispersion) {
  const bool before = badly_;
  if (dispersion > high_) badly_ = true;
  else if (dispersion < low_) badly_ = false;
  return badly_ != before;
}

AdaptiveLocalisation::Change AdaptiveLocalisation::update(double dispersion, int known_cells) {
  if (excursion_start_ < 0) excursion_start_ = known_cells;
  if (!hysteresis_.update(dispersion)) return Change::kNone;
  if (!hysteresis_.badly_localised()) {
    excursion_start_ = known_cells;
    return Change::kWell;
  }
  last_gain_ = known_cells - excursion_start_;
  if (growth_ <= 1.0 || last_gain_ >= min_gain_cells_) return Change::kBadly;
  // raise until the dispersion is under the high threshold again, so the excursion goes on
  double low = hysteresis_.low(), high = hysteresis_.high();
  do {
    scale_ *= growth_;
    low *= growth_;
    high *= growth_;
  } while (dispersion > high);
  hysteresis_ = LocalisationHysteresis(low, high);
  excursion_start_ = known_cells;
  return Change::kRaised;
}

void PrecisePoseMap::reset(const GridGeometry& geometry) {
  geometry_ = geometry;
  mask_.assign(static_cast<std::size_t>(geometry.size()), 0);
  count_ = 0;
}

void PrecisePoseMap::set(int cell, bool on) {
  std::uint8_t& m = mask_[static_cast<std::size_t>(cell)];
  if ((m != 0) == on) return;
  m = on ? 1 : 0;
  count_ += on ? 1 : -1;
}

void PrecisePoseMap::update(int cell, double dispersion, double low, double high, int clear_side) {
  if (cell < 0) return;
  set(cell, dispersion < low);
  if (dispersion > high) {
    const int cx = geometry_.cell_x(cell), cy = geometry_.cell_y(cell);
    const int lo = -(clear_side / 2), hi = clear_side - 1 + lo;
    for (int y = cy + lo; y <= cy + hi; ++y)
      for (int x = cx + lo; x <= cx + hi; ++x)
        if (geometry_.in_bounds(x, y)) set(geometry_.index(x, y), false);
  }
}

void PrecisePoseMap::cells_in(int x0, int y0, int x1, int y1, std::vector<int>& out) const {
  if (count_ == 0) return;
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, geometry_.width - 1);
  y1 = std::min(y1, geometry_.height - 1);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (mask_[static_cast<std::size_t>(geometry_.index(x, y))]) out.push_back(geometry_.index(x, y));
}

}  // namespace explora

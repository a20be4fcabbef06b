// Whether a covariance still is one: finite, symmetric and positive semi-definite within round-off.
// The filters and the trial ask this of every block they export or update, so a covariance that
// stops being positive definite ends the trial as failed (with the step) instead of feeding NaNs on.
#pragma once

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

namespace explora {

/// Empty when `p` (a small square block) is a covariance; else what is wrong, in words. A
/// negative eigenvalue counts only beyond `relative_tolerance` of the largest magnitude (plus
/// 1e-15, a variance of 3e-8 m), since the Joseph-form and symmetrised updates leave round-off of
/// that order.
template <class Derived>
std::string covariance_problem(const Eigen::MatrixBase<Derived>& p, double relative_tolerance = 1e-9) {
  using Matrix = Eigen::Matrix<double, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime>;
  const Matrix m = p;
  if (!m.allFinite()) return "has a non-finite entry";
  const double scale = std::max(m.cwiseAbs().maxCoeff(), 1e-300);
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-6 * scale) return "is not symmetric";
  Eigen::SelfAdjointEigenSolver<Matrix> eigen;
  if constexpr (Derived::RowsAtCompileTime == 2 || Derived::RowsAtCompileTime == 3) eigen.computeDirect(m, Eigen::EigenvaluesOnly);
  else eigen.compute(m, Eigen::EigenvaluesOnly);
  const double smallest = eigen.eigenvalues().minCoeff();
  if (smallest < -(relative_tolerance * scale + 1e-15))
    return "is not positive semi-definite (smallest eigenvalue " + std::to_string(smallest) + ")";
  return {};
}

}  // namespace explora

// Whether a covariance still is one: finite, symmetric and positive semi-definite within round-off.
// The filters and the trial ask this of every block they export or update, so a covariance that
// stops being positive definite ends the trial as failed (with the step) instead of feeding NaNs on.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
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
  // a Cholesky factorisation of the matrix lifted by the tolerance succeeds exactly when its
  // smallest eigenvalue is above -tolerance: cheap, and accurate where a closed-form 3 x 3
  // eigensolver is not (nearly singular clouds of particles)
  const double tolerance = relative_tolerance * scale + 1e-15;
  Matrix lifted = m;
  lifted.diagonal().array() += tolerance;
  if (Eigen::LLT<Matrix>(lifted).info() == Eigen::Success) return {};
  const double smallest = Eigen::SelfAdjointEigenSolver<Matrix>(m, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
  char text[96];
  std::snprintf(text, sizeof text, "is not positive semi-definite (smallest eigenvalue %.3g, largest entry %.3g)",
                smallest, scale);
  return text;
}

}  // namespace explora

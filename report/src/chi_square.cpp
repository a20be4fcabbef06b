#include "explora/report/chi_square.h"

#include <limits>

namespace explora::report {

Interval nees_band(int count) {
  if (count < 1) return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  const double k = count;
  const int dof = kPoseDof * count;
  return {chi2_quantile(0.025, dof) / k, chi2_quantile(0.975, dof) / k};
}

}  // namespace explora::report

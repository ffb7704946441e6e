// The chi-square quantile the consistency gates use (pose fits, light
// assignments): Wilson-Hilferty's cube-root normal approximation, within
// 1 % of the exact quantile for dof >= 2 at the gates used (z ~ 3).
#pragma once

#include <cmath>

namespace dockbench {

// The value a chi-square variable with `dof` degrees of freedom exceeds
// with the probability a standard normal exceeds `z` (z = 3.09: 0.1 %).
inline double ChiSquareQuantile(int dof, double z) {
  const double k = dof;
  const double a = 2.0 / (9.0 * k);
  const double q = 1.0 - a + z * std::sqrt(a);
  return k * q * q * q;
}

}  // namespace dockbench

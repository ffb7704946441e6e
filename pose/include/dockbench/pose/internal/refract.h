// Snell's law in vector form, shared by the flat and the dome port.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace dockbench::internal {

// d: unit direction of travel; n: unit surface normal pointing along the
// travel (d . n > 0); indices n1 before, n2 after. The refracted unit
// direction, or false on total internal reflection.
inline bool Refract(const Eigen::Vector3d& d, const Eigen::Vector3d& n, double n1,
                    double n2, Eigen::Vector3d* out) {
  const double cos1 = d.dot(n);
  const double ratio = n1 / n2;
  const double sin2_sq = ratio * ratio * (1.0 - cos1 * cos1);
  if (sin2_sq > 1.0) return false;
  *out = (ratio * (d - cos1 * n) + std::sqrt(1.0 - sin2_sq) * n).normalized();
  return true;
}

}  // namespace dockbench::internal

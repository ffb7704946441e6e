// Forward projection through a flat port (pose/flat_port.h), shared by
// AirRayToWaterPoint and the templated camera projection.
#pragma once

#include <algorithm>
#include <cmath>

#include "dockbench/pose/flat_port.h"

namespace dockbench::internal {

// The value of a double or of a ceres::Jet (its member a), without
// including Ceres here.
inline double ValueOf(double v) { return v; }
template <typename T>
double ValueOf(const T& v) {
  return ValueOf(v.a);
}

// Snell's condition for the air ray meeting the inner interface at radial
// distance s * r (r: the water point's distance from the port axis, z: its
// distance along it): inside_index sin(theta_0) - water_index sin(theta_w).
// Increasing in s; zero at the refraction point.
template <typename T>
T PortSnellResidual(const FlatPort& p, const T& z, const T& r, const T& s) {
  using std::sqrt;
  const T a = s * r;
  const T sin0 = a / sqrt(a * a + p.distance_mm * p.distance_mm);
  T advance = T(0.0);
  if (p.glass_thickness_mm > 0.0) {
    const T sin_g = p.inside_index * sin0 / p.glass_index;
    advance = p.glass_thickness_mm * sin_g / sqrt(T(1.0) - sin_g * sin_g);
  }
  const T delta = r - a - advance;
  const T h = z - p.distance_mm - p.glass_thickness_mm;
  return p.inside_index * sin0 - p.water_index * delta / sqrt(delta * delta + h * h);
}

// The paraxial limit of s as r -> 0 (small angles in the same condition).
inline double ParaxialPortFraction(const FlatPort& p, double z) {
  const double h = z - p.distance_mm - p.glass_thickness_mm;
  return 1.0 /
         (1.0 + p.inside_index * p.glass_thickness_mm / (p.glass_index * p.distance_mm) +
          p.inside_index * h / (p.water_index * p.distance_mm));
}

// Solves PortSnellResidual(s) = 0 on the bracket where every interface lets
// the ray through: regula falsi (Illinois) to the last bit.
inline PortStatus SolvePortFraction(const FlatPort& p, double z, double r, double* s,
                                    int* iterations) {
  *iterations = 0;
  if (!(z > p.distance_mm + p.glass_thickness_mm) || !std::isfinite(z) ||
      !std::isfinite(r))
    return PortStatus::kNotInWater;
  if (r < 1e-12 * z) {
    *s = ParaxialPortFraction(p, z);
    return PortStatus::kOk;
  }
  double lo = 0.0, hi = 1.0;
  // An inside index above the glass's or the water's bounds the air angle.
  const double limit =
      std::min(p.glass_thickness_mm > 0.0 ? p.glass_index : 1e9, p.water_index);
  if (p.inside_index > limit) {
    const double sin_max = limit / p.inside_index;
    const double a_max = p.distance_mm * sin_max / std::sqrt(1.0 - sin_max * sin_max);
    hi = std::min(1.0, (1.0 - 1e-12) * a_max / r);
  }
  double g_lo = PortSnellResidual(p, z, r, lo), g_hi = PortSnellResidual(p, z, r, hi);
  if (!(g_hi >= 0.0))
    return PortStatus::kTotalInternalReflection;  // beyond the critical angle
  if (!(g_lo < 0.0)) {
    *s = lo;
    return PortStatus::kOk;
  }
  int side = 0;
  for (int it = 0; it < 200; ++it) {
    *iterations = it + 1;
    const double m = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
    const double g = PortSnellResidual(p, z, r, m);
    if (g == 0.0 || hi - lo < 1e-16) {
      *s = m;
      return PortStatus::kOk;
    }
    if (g < 0.0) {
      lo = m;
      g_lo = g;
      if (side == -1) g_hi *= 0.5;
      side = -1;
    } else {
      hi = m;
      g_hi = g;
      if (side == 1) g_lo *= 0.5;
      side = 1;
    }
    if (std::abs(g) < 1e-15) {
      *s = m;
      return PortStatus::kOk;
    }
  }
  return PortStatus::kNoConvergence;
}

// d(PortSnellResidual)/ds at s, central differences (the final Newton step
// only needs it to about 1e-8).
inline double PortSnellSlope(const FlatPort& p, double z, double r, double s) {
  const double h = 1e-7;
  return (PortSnellResidual(p, z, r, s + h) - PortSnellResidual(p, z, r, s - h)) /
         (2.0 * h);
}

// The in-air ray direction (any length) that reaches X through the port, in
// any scalar type: solved in double, then one Newton step in T from the
// root carries the implicit-function derivative (ds = -dg / g').
template <typename T>
bool AirDirectionThroughPort(const FlatPort& p, const T* X, T* direction) {
  using std::sqrt;
  const Eigen::Vector3d n = p.Normal();
  const T z = X[0] * n.x() + X[1] * n.y() + X[2] * n.z();
  const T radial[3] = {X[0] - z * n.x(), X[1] - z * n.y(), X[2] - z * n.z()};
  const double zd = ValueOf(z);
  const double rd = std::sqrt(ValueOf(radial[0]) * ValueOf(radial[0]) +
                              ValueOf(radial[1]) * ValueOf(radial[1]) +
                              ValueOf(radial[2]) * ValueOf(radial[2]));
  double s = 0.0;
  int iterations = 0;
  if (SolvePortFraction(p, zd, rd, &s, &iterations) != PortStatus::kOk) return false;
  T sT = T(s);
  if (rd >= 1e-12 * zd) {
    const T r =
        sqrt(radial[0] * radial[0] + radial[1] * radial[1] + radial[2] * radial[2]);
    sT = T(s) - PortSnellResidual<T>(p, z, r, T(s)) / PortSnellSlope(p, zd, rd, s);
  }
  for (int i = 0; i < 3; ++i) direction[i] = p.distance_mm * n[i] + sT * radial[i];
  return true;
}

}  // namespace dockbench::internal

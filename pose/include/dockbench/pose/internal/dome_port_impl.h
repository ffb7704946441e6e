// Forward projection through a dome port (pose/dome_port.h), shared by
// AirRayToWaterPoint and the templated camera projection.
//
// In the plane of refraction (dome centre C at the origin, axis u towards
// the water point P, axis w towards the camera centre O's side) the air ray
// leaves O = (o_u, o_w) at angle theta; DomeAngleResidual is the signed
// angle between its water ray and the direction from its exit point to P.
#pragma once

#include <cmath>

#include "dockbench/pose/dome_port.h"
#include "dockbench/pose/internal/flat_port_impl.h"  // ValueOf

namespace dockbench::internal {

// Snell's law in the plane: d unit along the ray, n the unit surface normal
// along the ray's travel; false on total internal reflection.
template <typename T>
bool Refract2(const T d[2], const T n[2], double n1, double n2, T out[2]) {
  using std::sqrt;
  const T cos1 = d[0] * n[0] + d[1] * n[1];
  const double ratio = n1 / n2;
  const T sin2_sq = ratio * ratio * (T(1.0) - cos1 * cos1);
  if (!(ValueOf(sin2_sq) < 1.0)) return false;
  const T cos2 = sqrt(T(1.0) - sin2_sq);
  for (int i = 0; i < 2; ++i) out[i] = ratio * (d[i] - cos1 * n[i]) + cos2 * n[i];
  return true;
}

// Leaves `from` (inside the circle of `radius` about the origin) along unit
// `d`: the point where the ray meets the circle.
template <typename T>
bool ExitCircle(const T from[2], const T d[2], double radius, T at[2]) {
  using std::sqrt;
  const T b = from[0] * d[0] + from[1] * d[1];
  const T c = from[0] * from[0] + from[1] * from[1] - radius * radius;
  const T disc = b * b - c;
  if (!(ValueOf(c) < 0.0) || !(ValueOf(disc) > 0.0)) return false;
  const T t = -b + sqrt(disc);
  for (int i = 0; i < 2; ++i) at[i] = from[i] + t * d[i];
  return true;
}

// The ray from o along unit d through both spheres: exit point q on the
// outer one and unit direction e in the water.
template <typename T>
PortStatus TraceDome2(const DomePort& dome, const T o[2], const T d[2], T q[2], T e[2]) {
  T x1[2], d1[2];
  if (!ExitCircle(o, d, dome.inner_radius_mm, x1)) return PortStatus::kMissesInterface;
  const T n1[2] = {x1[0] / dome.inner_radius_mm, x1[1] / dome.inner_radius_mm};
  if (!Refract2(d, n1, dome.inside_index, dome.glass_index, d1))
    return PortStatus::kTotalInternalReflection;
  if (!ExitCircle(x1, d1, dome.outer_radius_mm, q)) return PortStatus::kMissesInterface;
  const T n2[2] = {q[0] / dome.outer_radius_mm, q[1] / dome.outer_radius_mm};
  if (!Refract2(d1, n2, dome.glass_index, dome.water_index, e))
    return PortStatus::kTotalInternalReflection;
  return PortStatus::kOk;
}

template <typename T>
PortStatus DomeAngleResidual(const DomePort& dome, const T o[2], const T& p_u,
                             const T& theta, T* g) {
  using std::atan2;
  using std::cos;
  using std::sin;
  const T d[2] = {cos(theta), sin(theta)};
  T q[2], e[2];
  const PortStatus s = TraceDome2(dome, o, d, q, e);
  if (s != PortStatus::kOk) return s;
  const T v[2] = {p_u - q[0], -q[1]};
  *g = atan2(e[0] * v[1] - e[1] * v[0], e[0] * v[0] + e[1] * v[1]);
  return PortStatus::kOk;
}

// The in-plane angle theta of the air ray from (o_u, o_w) that reaches
// (p_u, 0): the root of DomeAngleResidual, bracketed outwards from the
// straight line to P (the root is within the few milliradians a dome bends
// a ray by), then regula falsi (Illinois) to the last bit.
inline PortStatus SolveDomeAngle(const DomePort& dome, double o_u, double o_w, double p_u,
                                 double* theta, int* iterations) {
  *iterations = 0;
  const double o[2] = {o_u, o_w};
  auto g = [&](double t, double* value) {
    return DomeAngleResidual(dome, o, p_u, t, value);
  };
  const double t0 = std::atan2(-o_w, p_u - o_u);
  double g0 = 0.0;
  PortStatus s = g(t0, &g0);
  if (s != PortStatus::kOk) return s;
  if (g0 == 0.0) {
    *theta = t0;
    return PortStatus::kOk;
  }
  double lo = t0, hi = t0, g_lo = g0, g_hi = g0;
  bool bracketed = false;
  // The residual is close to linear in theta: a Newton step from the
  // straight line, overshot by half, brackets the root at once in practice;
  // the outward search below is the fallback.
  double g_h = 0.0;
  const double h = 1e-7;
  if (g(t0 + h, &g_h) == PortStatus::kOk && g_h != g0) {
    const double step = -1.5 * g0 * h / (g_h - g0);
    double v = 0.0;
    if (std::isfinite(step) && std::abs(step) < 0.8 &&
        g(t0 + step, &v) == PortStatus::kOk && (v < 0.0) != (g0 < 0.0)) {
      lo = std::min(t0, t0 + step);
      hi = std::max(t0, t0 + step);
      g_lo = step < 0.0 ? v : g0;
      g_hi = step < 0.0 ? g0 : v;
      bracketed = true;
    }
  }
  for (double step = 1e-6; step < 0.8 && !bracketed; step *= 4.0) {
    for (double t : {t0 - step, t0 + step}) {
      double v = 0.0;
      if (g(t, &v) != PortStatus::kOk) continue;
      if ((v < 0.0) != (g0 < 0.0)) {
        lo = std::min(t, t0);
        hi = std::max(t, t0);
        g_lo = t < t0 ? v : g0;
        g_hi = t < t0 ? g0 : v;
        bracketed = true;
        break;
      }
    }
  }
  if (!bracketed) return PortStatus::kNoConvergence;
  int side = 0;
  for (int it = 0; it < 200; ++it) {
    *iterations = it + 1;
    const double m = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
    double gm = 0.0;
    s = g(m, &gm);
    if (s != PortStatus::kOk) return s;
    if (gm == 0.0 || hi - lo < 1e-15 || std::abs(gm) < 1e-16) {
      *theta = m;
      return PortStatus::kOk;
    }
    if ((gm < 0.0) == (g_lo < 0.0)) {
      lo = m;
      g_lo = gm;
      if (side == -1) g_hi *= 0.5;
      side = -1;
    } else {
      hi = m;
      g_hi = gm;
      if (side == 1) g_lo *= 0.5;
      side = 1;
    }
  }
  return PortStatus::kNoConvergence;
}

// The in-air ray direction (unit) that reaches X (camera frame, mm) through
// the dome, in any scalar type: solved in double, then one Newton step in T
// from the root carries the implicit-function derivative.
template <typename T>
PortStatus AirDirectionThroughDome(const DomePort& dome, const T* X, T* direction,
                                   int* iterations = nullptr) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (iterations) *iterations = 0;
  const Eigen::Vector3d& off = dome.camera_offset_mm;
  const T p[3] = {X[0] + off.x(), X[1] + off.y(), X[2] + off.z()};  // dome-centred
  const T p_u = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  if (!(ValueOf(p_u) > dome.outer_radius_mm) || !std::isfinite(ValueOf(p_u)))
    return PortStatus::kNotInWater;
  const T u[3] = {p[0] / p_u, p[1] / p_u, p[2] / p_u};
  const T o_u = off.x() * u[0] + off.y() * u[1] + off.z() * u[2];
  const T w_raw[3] = {off.x() - o_u * u[0], off.y() - o_u * u[1], off.z() - o_u * u[2]};
  const T o_w = sqrt(w_raw[0] * w_raw[0] + w_raw[1] * w_raw[1] + w_raw[2] * w_raw[2]);
  if (!(ValueOf(o_w) > 1e-12 * dome.inner_radius_mm)) {
    // On the line through both centres the ray is radial: no refraction.
    const T n = sqrt(X[0] * X[0] + X[1] * X[1] + X[2] * X[2]);
    for (int i = 0; i < 3; ++i) direction[i] = X[i] / n;
    return PortStatus::kOk;
  }
  double theta = 0.0;
  int its = 0;
  const PortStatus s =
      SolveDomeAngle(dome, ValueOf(o_u), ValueOf(o_w), ValueOf(p_u), &theta, &its);
  if (iterations) *iterations = its;
  if (s != PortStatus::kOk) return s;
  // d(residual)/d(theta) at the root, central differences (the Newton step
  // only needs it to about 1e-8).
  const double od[2] = {ValueOf(o_u), ValueOf(o_w)};
  const double h = 1e-7;
  double g_plus = 0.0, g_minus = 0.0;
  if (DomeAngleResidual(dome, od, ValueOf(p_u), theta + h, &g_plus) != PortStatus::kOk ||
      DomeAngleResidual(dome, od, ValueOf(p_u), theta - h, &g_minus) != PortStatus::kOk)
    return PortStatus::kNoConvergence;
  const double slope = (g_plus - g_minus) / (2.0 * h);
  if (!(std::abs(slope) > 0.0)) return PortStatus::kNoConvergence;
  const T o2[2] = {o_u, o_w};
  T g_at = T(0.0);
  if (DomeAngleResidual(dome, o2, p_u, T(theta), &g_at) != PortStatus::kOk)
    return PortStatus::kNoConvergence;
  const T theta_t = T(theta) - g_at / slope;
  const T c = cos(theta_t), sn = sin(theta_t);
  for (int i = 0; i < 3; ++i) direction[i] = c * u[i] + sn * (w_raw[i] / o_w);
  return PortStatus::kOk;
}

}  // namespace dockbench::internal

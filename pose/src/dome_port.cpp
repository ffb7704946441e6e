#include "dockbench/pose/dome_port.h"

#include <cmath>

#include "dockbench/pose/internal/dome_port_impl.h"
#include "dockbench/pose/internal/refract.h"

namespace dockbench {

bool DomePort::Validate(std::string* error) const {
  std::string why;
  for (double v :
       {inner_radius_mm, outer_radius_mm, glass_index, water_index, inside_index})
    if (!std::isfinite(v)) why = "dome_port: a non-finite value";
  if (!camera_offset_mm.allFinite())
    why = "dome_port.camera_offset_mm: a non-finite value";
  if (!why.empty()) {
  } else if (!(inner_radius_mm > 0.0) || inner_radius_mm > 1e5) {
    why = "dome_port.inner_radius_mm: must be in (0, 1e5]";
  } else if (!(outer_radius_mm > inner_radius_mm) || outer_radius_mm > 1e5) {
    why =
        "dome_port.outer_radius_mm: must exceed inner_radius_mm (the shell has a "
        "thickness) and be <= 1e5";
  } else if (!(camera_offset_mm.norm() < 0.9 * inner_radius_mm)) {
    why =
        "dome_port.camera_offset_mm: the camera centre must lie inside the dome "
        "(|offset| below 0.9 of "
        "the inner radius)";
  } else if (!(glass_index >= 1.0 && glass_index <= 2.0)) {
    why = "dome_port.glass_index: must be in [1.0, 2.0]";
  } else if (!(water_index >= 1.29 && water_index <= 1.40)) {
    why = "dome_port.water_index: must be in [1.29, 1.40] (water is 1.33 to 1.35)";
  } else if (!(inside_index >= 1.0 && inside_index <= 2.0)) {
    why = "dome_port.inside_index: must be in [1.0, 2.0]";
  }
  if (!why.empty() && error) *error = why;
  return why.empty();
}

namespace {

// Where the ray from `from` (inside the sphere about the origin) along unit
// d leaves the sphere of `radius`.
bool ExitSphere(const Eigen::Vector3d& from, const Eigen::Vector3d& d, double radius,
                Eigen::Vector3d* at) {
  const double b = from.dot(d), c = from.squaredNorm() - radius * radius;
  const double disc = b * b - c;
  if (!(c < 0.0) || !(disc > 0.0)) return false;
  *at = from + (-b + std::sqrt(disc)) * d;
  return true;
}

}  // namespace

PortRay RefractThroughDome(const DomePort& dome, const Eigen::Vector3d& air_direction) {
  PortRay ray;
  const Eigen::Vector3d d = air_direction.normalized();
  if (!d.allFinite()) return ray;
  const Eigen::Vector3d o = dome.camera_offset_mm;  // dome-centred frame, camera axes
  Eigen::Vector3d x1, x2, in_glass;
  if (!ExitSphere(o, d, dome.inner_radius_mm, &x1)) return ray;
  if (!internal::Refract(d, x1 / dome.inner_radius_mm, dome.inside_index,
                         dome.glass_index, &in_glass)) {
    ray.status = PortStatus::kTotalInternalReflection;
    return ray;
  }
  if (!ExitSphere(x1, in_glass, dome.outer_radius_mm, &x2)) return ray;
  if (!internal::Refract(in_glass, x2 / dome.outer_radius_mm, dome.glass_index,
                         dome.water_index, &ray.direction)) {
    ray.status = PortStatus::kTotalInternalReflection;
    return ray;
  }
  ray.origin_mm = x2 - o;
  ray.status = PortStatus::kOk;
  return ray;
}

PortPoint AirRayToWaterPoint(const DomePort& dome, const Eigen::Vector3d& X) {
  PortPoint out;
  double direction[3];
  out.status =
      internal::AirDirectionThroughDome(dome, X.data(), direction, &out.iterations);
  if (out.ok())
    out.air_direction = Eigen::Vector3d(direction[0], direction[1], direction[2]);
  return out;
}

}  // namespace dockbench

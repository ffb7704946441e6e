#include "dockbench/pose/flat_port.h"

#include <Eigen/Geometry>
#include <cmath>

#include "dockbench/pose/internal/flat_port_impl.h"
#include "dockbench/pose/internal/refract.h"

namespace dockbench {

Eigen::Vector3d FlatPort::Normal() const {
  const double d = M_PI / 180.0;
  return (Eigen::AngleAxisd(tilt_x_deg * d, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(tilt_y_deg * d, Eigen::Vector3d::UnitY()) *
          Eigen::Vector3d::UnitZ());
}

bool FlatPort::Validate(std::string* error) const {
  std::string why;
  for (double v : {distance_mm, tilt_x_deg, tilt_y_deg, glass_thickness_mm, glass_index,
                   water_index, inside_index})
    if (!std::isfinite(v)) why = "flat_port: a non-finite value";
  if (!why.empty()) {
  } else if (!(distance_mm > 0.0) || distance_mm > 1e5) {
    why = "flat_port.distance_mm: must be in (0, 1e5]";
  } else if (std::abs(tilt_x_deg) >= 60.0 || std::abs(tilt_y_deg) >= 60.0) {
    why =
        "flat_port.tilt_x_deg / tilt_y_deg: must be below 60 deg (a port normal tilted "
        "further makes "
        "most rays miss the interface)";
  } else if (!(glass_thickness_mm >= 0.0) || glass_thickness_mm > 1e3) {
    why = "flat_port.glass_thickness_mm: must be in [0, 1000]";
  } else if (!(glass_index >= 1.0 && glass_index <= 2.0)) {
    why = "flat_port.glass_index: must be in [1.0, 2.0]";
  } else if (!(water_index >= 1.29 && water_index <= 1.40)) {
    why = "flat_port.water_index: must be in [1.29, 1.40] (water is 1.33 to 1.35)";
  } else if (!(inside_index >= 1.0 && inside_index <= 2.0)) {
    why = "flat_port.inside_index: must be in [1.0, 2.0]";
  }
  if (!why.empty() && error) *error = why;
  return why.empty();
}

bool WaterRefractiveIndex(double S, double T, double lambda, double* index,
                          std::string* error) {
  if (!(S >= 0.0 && S <= 35.0) || !(T >= 0.0 && T <= 30.0) ||
      !(lambda >= 400.0 && lambda <= 700.0)) {
    if (error)
      *error =
          "water index: salinity 0-35 ppt, temperature 0-30 C, wavelength 400-700 nm "
          "(Quan & Fry's range)";
    return false;
  }
  *index = 1.31405 + (1.779e-4 - 1.05e-6 * T + 1.6e-8 * T * T) * S - 2.02e-6 * T * T +
           (15.868 + 0.01155 * S - 0.00423 * T) / lambda - 4382.0 / (lambda * lambda) +
           1.1455e6 / (lambda * lambda * lambda);
  return true;
}

const char* PortStatusName(PortStatus s) {
  switch (s) {
    case PortStatus::kOk:
      return "ok";
    case PortStatus::kMissesInterface:
      return "misses_interface";
    case PortStatus::kTotalInternalReflection:
      return "total_internal_reflection";
    case PortStatus::kNotInWater:
      return "not_in_water";
    case PortStatus::kNoConvergence:
      return "no_convergence";
  }
  return "unknown";
}

PortRay RefractThroughPort(const FlatPort& port, const Eigen::Vector3d& air_direction) {
  PortRay ray;
  const Eigen::Vector3d n = port.Normal();
  const Eigen::Vector3d d = air_direction.normalized();
  const double along = d.dot(n);
  if (!(along > 1e-12) || !d.allFinite()) {
    ray.status = PortStatus::kMissesInterface;
    return ray;
  }
  Eigen::Vector3d p = d * (port.distance_mm / along);  // on the inner interface
  Eigen::Vector3d dir = d;
  if (port.glass_thickness_mm > 0.0) {
    Eigen::Vector3d in_glass;
    if (!internal::Refract(dir, n, port.inside_index, port.glass_index, &in_glass)) {
      ray.status = PortStatus::kTotalInternalReflection;
      return ray;
    }
    p += in_glass * (port.glass_thickness_mm / in_glass.dot(n));
    dir = in_glass;
    if (!internal::Refract(dir, n, port.glass_index, port.water_index, &ray.direction)) {
      ray.status = PortStatus::kTotalInternalReflection;
      return ray;
    }
  } else if (!internal::Refract(dir, n, port.inside_index, port.water_index,
                                &ray.direction)) {
    ray.status = PortStatus::kTotalInternalReflection;
    return ray;
  }
  ray.origin_mm = p;
  ray.status = PortStatus::kOk;
  return ray;
}

PortPoint AirRayToWaterPoint(const FlatPort& port, const Eigen::Vector3d& X) {
  PortPoint out;
  const Eigen::Vector3d n = port.Normal();
  const double z = X.dot(n);
  const Eigen::Vector3d radial = X - z * n;
  double s = 0.0;
  out.status = internal::SolvePortFraction(port, z, radial.norm(), &s, &out.iterations);
  if (!out.ok()) return out;
  out.air_direction = port.distance_mm * n + s * radial;
  return out;
}

}  // namespace dockbench

// A camera behind a flat port: the in-air camera (intrinsics, distortion)
// looks through a plane interface, an optional glass layer, into water.
// Frames and units: the camera optical frame (pose/camera.h), mm.
//
//   inner interface: the plane n . X = distance_mm (n the port normal, unit,
//     pointing into the water; n = Rx(tilt_x) Ry(tilt_y) (0, 0, 1));
//   glass between n . X = distance_mm and n . X = distance_mm + glass_thickness_mm;
//   water beyond. Indices: inside_index (air, 1.0; more for an oil-filled
//   housing), glass_index, water_index.
//
// Back-projection traces the pixel's ray exactly with Snell's law. Forward
// projection finds the refraction point exactly: in the plane of refraction
// (the port axis through the camera centre and the point) the unknown is one
// number, the fraction s of the point's radial distance at which the air
// ray meets the inner interface; Snell's condition is monotone in s, so a
// bracketed Newton solve finds its unique root to machine precision (the
// single-interface case is Agrawal et al.'s quartic; this solves the same
// equation without forming the polynomial, with or without glass).
#pragma once

#include <Eigen/Core>
#include <string>

namespace dockbench {

struct FlatPort {
  double distance_mm = 0.0;  // camera centre to the inner interface, along n
  double tilt_x_deg = 0.0, tilt_y_deg = 0.0;
  double glass_thickness_mm = 0.0;
  double glass_index = 1.49;  // acrylic; 1.52 for BK7 glass
  double water_index = 1.333;
  double inside_index = 1.0;

  Eigen::Vector3d Normal() const;
  // Physical ranges: distance > 0, tilt below 60 deg, thickness >= 0,
  // indices in [1.0, 2.0] (water in [1.29, 1.40]); finite.
  bool Validate(std::string* error) const;
};

// Refractive index of water (Quan & Fry 1995, the empirical fit to Austin
// and Halikas' data): salinity in ppt (0 fresh, 35 sea), temperature in deg C,
// wavelength in nm; valid 0-30 C, 0-35 ppt, 400-700 nm (fresh 20 C 589 nm:
// 1.3330; sea water: 1.3394). False outside the range of the fit.
bool WaterRefractiveIndex(double salinity_ppt, double temperature_c, double wavelength_nm,
                          double* index, std::string* error);

enum class PortStatus {
  kOk = 0,
  kMissesInterface,  // the ray never reaches the port (points away from it)
  kTotalInternalReflection,
  kNotInWater,  // forward: the point is not beyond the port
  kNoConvergence,
};
const char* PortStatusName(PortStatus status);

struct PortRay {
  PortStatus status = PortStatus::kMissesInterface;
  Eigen::Vector3d origin_mm = Eigen::Vector3d::Zero();  // on the outer interface
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // unit, in the water
  bool ok() const { return status == PortStatus::kOk; }
};

// The in-air ray (direction from the camera centre, any length) continued
// through the port into the water.
PortRay RefractThroughPort(const FlatPort& port, const Eigen::Vector3d& air_direction);

struct PortPoint {
  PortStatus status = PortStatus::kNotInWater;
  Eigen::Vector3d air_direction =
      Eigen::Vector3d::Zero();  // camera centre -> inner interface point
  int iterations = 0;
  bool ok() const { return status == PortStatus::kOk; }
};

// The in-air ray that reaches the water point X_cam (mm) through the port.
PortPoint AirRayToWaterPoint(const FlatPort& port,
                             const Eigen::Vector3d& point_in_cam_mm);

}  // namespace dockbench

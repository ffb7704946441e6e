// A camera behind a dome port: the in-air camera (intrinsics, distortion)
// looks through a thick spherical shell into water. Frames and units: the
// camera optical frame (pose/camera.h, x right, y down, z forward), mm.
//
//   the dome's centre C sits at -camera_offset_mm in the camera frame (the
//     offset is the camera centre minus the dome centre, camera axes: a
//     camera 7 mm behind the centre has camera_offset_mm = (0, 0, -7));
//   inner interface |X - C| = inner_radius_mm, outer |X - C| = outer_radius_mm;
//   the shell (glass or acrylic, glass_index) between them, inside_index
//   (air) within, water_index beyond.
//
// Every surface normal passes through C, so a ray stays in the plane that
// holds the camera centre, C and the ray: a centred camera (offset zero)
// sees every ray pass unrefracted and is exactly the in-air pinhole; a
// decentred one is not central, and no pinhole absorbs its error at all
// ranges (calib/port_prediction.h measures by how much).
//
// Back-projection traces the pixel's ray exactly with Snell's law at both
// spheres. Forward projection finds the in-plane angle of the air ray whose
// water ray meets the point: one unknown, bracketed and solved to machine
// precision, then one Newton step in the scalar type so Ceres gets the
// implicit-function derivative (the flat port does the same).
// The model is the whole sphere: a real dome is a hemisphere or less, and
// rays that would leave through its rim are not modelled (none do within
// the field of view of a camera inside it).
#pragma once

#include <Eigen/Core>
#include <string>

#include "dockbench/pose/flat_port.h"  // PortStatus, PortRay, PortPoint

namespace dockbench {

struct DomePort {
  double inner_radius_mm = 0.0;
  double outer_radius_mm = 0.0;
  double glass_index =
      1.49;  // acrylic; 1.495 for the dome-port set's glass; 1.52 for BK7
  double water_index = 1.333;
  double inside_index = 1.0;
  Eigen::Vector3d camera_offset_mm =
      Eigen::Vector3d::Zero();  // camera centre - dome centre, camera axes

  double ThicknessMm() const { return outer_radius_mm - inner_radius_mm; }
  Eigen::Vector3d CentreInCameraMm() const { return -camera_offset_mm; }
  // Physical ranges: 0 < inner < outer <= 1e5 mm, the camera centre inside
  // the inner sphere (|offset| below 0.9 of the inner radius), indices in
  // [1.0, 2.0] (water in [1.29, 1.40]); finite.
  bool Validate(std::string* error) const;
};

// The in-air ray (direction from the camera centre, any length) continued
// through the dome into the water.
PortRay RefractThroughDome(const DomePort& dome, const Eigen::Vector3d& air_direction);

// The in-air ray that reaches the water point X_cam (mm) through the dome.
PortPoint AirRayToWaterPoint(const DomePort& dome,
                             const Eigen::Vector3d& point_in_cam_mm);

}  // namespace dockbench

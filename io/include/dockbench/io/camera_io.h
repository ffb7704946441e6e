// Camera intrinsics files.
//
// Reads both formats users have:
//  - ROS camera_info YAML (camera_name, image_width, image_height,
//    camera_matrix{rows,cols,data}, distortion_model, distortion_coefficients,
//    rectification_matrix, projection_matrix), distortion_model one of
//    plumb_bob, rational_polynomial, equidistant (also: radtan, fisheye, none);
//  - OpenCV FileStorage YAML as written by calibrateCamera samples
//    (%YAML:1.0 header, camera_matrix / distortion_coefficients as
//    !!opencv-matrix, image_width / image_height).
// Both may carry dockbench's `flat_port:` block (distance_mm, tilt_x_deg,
// tilt_y_deg, glass_thickness_mm, glass_index, water_index, inside_index;
// pose/flat_port.h), or its `dome_port:` block (inner_radius_mm,
// outer_radius_mm, glass_index, water_index, inside_index,
// camera_offset_mm: [x, y, z]; pose/dome_port.h): the camera then projects
// through the port.
// Errors are "<file>: <field>: <reason>".
#pragma once

#include <optional>
#include <string>

#include "dockbench/pose/camera.h"

namespace dockbench::io {

std::optional<CameraModel> ReadCameraFile(const std::string& path, std::string* error);
// Same, from YAML text; `source_name` is used in error messages.
std::optional<CameraModel> ParseCameraYaml(const std::string& text,
                                           const std::string& source_name,
                                           std::string* error);

// A port description on its own (calib-water --port): the keys of the
// flat_port or the dome_port block at the top level, `type: flat` or
// `type: dome` (a file with inner_radius_mm is a dome without it), and the
// dome's thickness_mm may stand for outer_radius_mm; `water:
// {salinity_ppt, temperature_c, wavelength_nm}` may stand for water_index
// (WaterRefractiveIndex).
struct PortDescription {
  std::optional<FlatPort> flat;  // exactly one of the two
  std::optional<DomePort> dome;
  double WaterIndex() const;
  const char* Kind() const;  // "flat", "dome"
  bool Validate(std::string* error) const;
  void ApplyTo(
      CameraModel* camera) const;  // the camera then looks through this port alone
};
std::optional<PortDescription> ReadPortFile(const std::string& path, std::string* error);
std::optional<PortDescription> ParsePortYaml(const std::string& text,
                                             const std::string& source_name,
                                             std::string* error);

std::string CameraToRosYaml(const CameraModel& camera);
std::string CameraToOpenCvYaml(const CameraModel& camera);
bool WriteCameraRosYaml(const CameraModel& camera, const std::string& path,
                        std::string* error);

}  // namespace dockbench::io

// What a flat port does to a camera, without water images: the best pinhole
// (radial-tangential) model of a port camera over a range of distances, and
// how wrong that pinhole is at each range, in pixels and in the pose of a
// docking station computed with it. A camera behind a flat port is not
// central (its rays in the water do not meet in one point), so one pinhole
// is exact at no range unless the port distance is zero; this is what tells
// a user whether the pose tools may use a pinhole model in water.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dockbench/pose/camera.h"

namespace dockbench::calib {

struct EquivalentPinholeOptions {
  double min_range_mm = 1000.0,
         max_range_mm = 15000.0;  // points fitted at ranges in between
  int ranges = 8;                 // geometric steps
  double grid_step_px = 40.0;
  bool fix_k3 = false;  // k3 starts from the in-air camera's
  bool Validate(std::string* error) const;
};

struct EquivalentPinhole {
  bool ok = false;
  std::string message;
  CameraModel pinhole;  // radtan, no port
  double rms_px = 0.0;  // over the fitted grid and ranges
};

// `port_camera` has a flat_port; the pinhole is fitted to its pixels of
// points at the ranges (distance along each pixel's ray in the water).
EquivalentPinhole FitEquivalentPinhole(const CameraModel& port_camera,
                                       const EquivalentPinholeOptions& options = {});

// The in-air camera with every angle scaled as a thin flat port would at
// the centre of the image: focal lengths times the water index, distortion
// unchanged (the hand rule users apply).
CameraModel ScaledFocalPinhole(const CameraModel& in_air, double water_index);

struct RangeError {
  double range_mm = 0.0;
  double rms_px = 0.0,
         max_px =
             0.0;  // pinhole vs port pixels of points at this range, over the image grid
  // Pose of a station (its landmarks) at this range, from the port pixels
  // with the pinhole model: worst over the poses tried. NaN without a
  // layout, or when the station does not fit in the image at this range.
  double position_error_mm = 0.0, position_error_percent = 0.0, rotation_error_deg = 0.0;
};

// At each range: pixel error of `pinhole` against `port_camera`, and, when
// landmarks are given (station frame, mm), the pose error of the station
// seen head-on on the axis and off-axis at a third of the half field of view.
std::vector<RangeError> PinholeErrorByRange(
    const CameraModel& port_camera, const CameraModel& pinhole,
    const std::vector<double>& ranges_mm,
    const std::vector<Eigen::Vector3d>& landmarks_mm, double grid_step_px = 40.0);

}  // namespace dockbench::calib

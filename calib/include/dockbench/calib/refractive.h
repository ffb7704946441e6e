// Refractive calibration through a flat or a dome port: the in-air camera
// (intrinsics, distortion) stays fixed; the port in front of it and every
// in-water view's pose are estimated with Ceres from corners seen through
// the port. Flat: the distance from the camera centre, the normal's tilt,
// optionally the water index. Dome: the camera centre's offset from the
// dome centre (what decides how far from a pinhole the camera is),
// optionally the radii within a stated tolerance and the water index. Glass
// thickness and index come from the port description, because they are
// known from the housing and barely observable from corners.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dockbench/calib/calibration_status.h"
#include "dockbench/calib/view.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/rigid3.h"
#include "dockbench/pose/termination.h"

namespace dockbench::calib {

struct RefractiveOptions {
  FlatPort initial_port;  // start, and the fixed glass / indices
  bool estimate_distance = true;
  bool estimate_tilt = true;
  bool estimate_water_index = false;
  double huber_px = 0.0;
  int max_iterations = 200;
  bool Validate(std::string* error) const;
};

struct DomeRefractiveOptions {
  DomePort initial_dome;  // start (offset), and the radii / indices
  bool estimate_offset = true;
  // > 0: both radii estimated too, drawn to initial_dome's by a Gaussian
  // prior of this 1-sigma (below half the shell's thickness).
  double radius_tolerance_mm = 0.0;
  bool estimate_water_index = false;
  double huber_px = 0.0;
  int max_iterations = 200;
  bool Validate(std::string* error) const;
};

struct RefractiveResult {
  CalibrationStatus status = CalibrationStatus::kSolverFailed;
  std::string message;
  CameraModel camera;  // the in-air camera with the estimated flat_port or dome_port
  double rms_px = 0.0;
  std::vector<double> per_view_rms_px;
  std::vector<Rigid3d> cam_from_target;  // per view, mm
  // Flat: distance_mm, tilt_x_deg, tilt_y_deg, water_index; dome:
  // offset_x_mm, offset_y_mm, offset_z_mm, inner_radius_mm, outer_radius_mm,
  // water_index. 1-sigma (0 when held) from the covariance scaled by the
  // residual variance.
  std::vector<std::string> parameter_names;
  std::vector<double> parameter_sigma;
  int iterations = 0;
  Termination termination = Termination::kNotRun;
  std::string termination_message;  // Ceres's summary message
  bool ok() const { return status == CalibrationStatus::kOk; }
};

// `in_air` must be a calibrated camera without a port (the in-air
// calibration); `views` are in-water views of the target.
RefractiveResult CalibrateFlatPort(const CameraModel& in_air,
                                   const std::vector<CalibrationView>& views,
                                   const RefractiveOptions& options);

// The same through a dome port.
RefractiveResult CalibrateDomePort(const CameraModel& in_air,
                                   const std::vector<CalibrationView>& views,
                                   const DomeRefractiveOptions& options);

// k-fold over views as CrossValidateCalibration: the port is estimated on
// the other folds, each held-out view is posed through it (pose tools, port
// model) and its RMS taken.
struct CrossValidation;
CrossValidation CrossValidateFlatPort(const CameraModel& in_air,
                                      const std::vector<CalibrationView>& views,
                                      const RefractiveOptions& options, int folds);
CrossValidation CrossValidateDomePort(const CameraModel& in_air,
                                      const std::vector<CalibrationView>& views,
                                      const DomeRefractiveOptions& options, int folds);

}  // namespace dockbench::calib

// Flat-port refractive calibration: the in-air camera (intrinsics,
// distortion) stays fixed; the port in front of it (distance from the camera
// centre, normal tilt, optionally the water index) and every in-water view's
// pose are estimated with Ceres from corners seen through the port. Glass
// thickness and index come from the port description, because they are
// known from the housing and barely observable from corners.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dockbench/calib/view.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/rigid3.h"
#include "dockbench/pose/status.h"

namespace dockbench {

struct RefractiveOptions {
  FlatPort initial_port;          // start, and the fixed glass / indices
  bool estimate_distance = true;
  bool estimate_tilt = true;
  bool estimate_water_index = false;
  double huber_px = 0.0;
  int max_iterations = 200;
  bool Validate(std::string* error) const;
};

struct RefractiveResult {
  PoseStatus status = PoseStatus::kNoSolution;
  std::string message;
  CameraModel camera;  // the in-air camera with the estimated flat_port
  double rms_px = 0.0;
  std::vector<double> per_view_rms_px;
  std::vector<Rigid3d> cam_from_target;  // per view, mm
  // distance_mm, tilt_x_deg, tilt_y_deg, water_index: value and 1-sigma
  // (0 when held), from the covariance scaled by the residual variance.
  std::vector<std::string> parameter_names;
  std::vector<double> parameter_sigma;
  int iterations = 0;
  std::string termination;
  bool ok() const { return status == PoseStatus::kOk; }
};

// `in_air` must be a calibrated camera without a port (the in-air
// calibration); `views` are in-water views of the target.
RefractiveResult CalibrateFlatPort(const CameraModel& in_air, const std::vector<CalibrationView>& views,
                                   const RefractiveOptions& options);

// k-fold over views as CrossValidateCalibration: the port is estimated on
// the other folds, each held-out view is posed through it (pose tools, port
// model) and its RMS taken.
struct CrossValidation;
CrossValidation CrossValidateFlatPort(const CameraModel& in_air, const std::vector<CalibrationView>& views,
                                      const RefractiveOptions& options, int folds);

}  // namespace dockbench

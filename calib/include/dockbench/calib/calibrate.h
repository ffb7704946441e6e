// In-air intrinsic calibration: OpenCV's calibrateCamera gives the start,
// then a Ceres bundle adjustment refines the intrinsics, the distortion and
// every view's pose jointly, minimising the pixel reprojection error of all
// corners (the same cost as OpenCV's, solved to tighter tolerances).
// Camera model: pinhole with OpenCV's radial-tangential distortion
// (k1, k2, p1, p2, k3); coefficients can be fixed.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dockbench/pose/camera.h"
#include "dockbench/pose/rigid3.h"
#include "dockbench/pose/status.h"

namespace dockbench {

struct CalibrationView {
  std::string name;
  std::vector<Eigen::Vector3d> object_points_mm;  // target frame, z = 0
  std::vector<Eigen::Vector2d> image_points_px;
};

struct CalibrationOptions {
  bool fix_k3 = false;
  bool zero_tangent = false;      // p1 = p2 = 0
  bool fix_aspect_ratio = false;  // fy / fx kept at 1 (as CALIB_FIX_ASPECT_RATIO with ratio 1)
  int max_iterations = 200;
  bool Validate(std::string* error) const;
};

struct CalibrationResult {
  PoseStatus status = PoseStatus::kNoSolution;
  std::string message;
  CameraModel camera;
  double rms_px = 0.0;          // sqrt(sum |r|^2 / number of corners), as OpenCV reports it
  double opencv_rms_px = 0.0;   // calibrateCamera's, the starting point
  std::vector<double> per_view_rms_px;
  std::vector<Rigid3d> cam_from_target;  // per view, mm
  // 1-sigma of fx, fy, cx, cy, k1, k2, p1, p2, k3 (0 for fixed ones), from
  // the covariance scaled by the residual variance; empty when unavailable.
  std::vector<double> parameter_sigma;
  int iterations = 0;
  std::string termination;
  bool ok() const { return status == PoseStatus::kOk; }
};

CalibrationResult CalibrateCamera(const std::vector<CalibrationView>& views, int width_px,
                                  int height_px, const CalibrationOptions& options = {});

// k-fold cross-validation over views: view i is held out in fold i % folds;
// each fold is calibrated on the others, then every held-out view's pose is
// estimated with those intrinsics fixed (dockbench's pose pipeline) and its
// RMS taken. A held-out RMS well above the training RMS means the model has
// more parameters than the views support.
struct CrossValidation {
  bool ok = false;
  std::string message;
  int folds = 0;
  std::vector<double> train_rms_px, test_rms_px;  // per fold
  double train_rms_px_all = 0.0, test_rms_px_all = 0.0;  // over all corners of all folds
};
CrossValidation CrossValidateCalibration(const std::vector<CalibrationView>& views, int width_px,
                                         int height_px, const CalibrationOptions& options, int folds);

}  // namespace dockbench

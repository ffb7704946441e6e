// Intrinsic calibration: OpenCV's closed-form start (initCameraMatrix2D,
// then solvePnP per view), then a Ceres bundle adjustment of the
// intrinsics, the distortion and every view's pose, minimising the pixel
// reprojection error of all corners (OpenCV's cost, solved to tighter
// tolerances). Camera models: pinhole with OpenCV's radial-tangential
// distortion (k1, k2, p1, p2, k3; any of them can be held) and OpenCV's
// equidistant fisheye (k1..k4).
//
// Outlier rule (when outlier_sigma > 0): the corner-error scale is
// sigma = median(|r|) / 1.1774 (|r| of a 2-D Gaussian corner error is Rayleigh
// distributed, its median is 1.1774 sigma); a corner with |r| > outlier_sigma *
// sigma is dropped, then a view whose RMS exceeds view_outlier_ratio times the
// median view RMS, and the problem is solved again, until nothing changes.
// Every dropped corner and view is listed in the result.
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

struct CalibrationOptions {
  DistortionModel model = DistortionModel::kRadTan;  // kRadTan or kFisheye
  bool fix_k3 = false;                               // radtan: k3 = 0
  bool zero_tangent = false;                         // radtan: p1 = p2 = 0
  bool fix_aspect_ratio = false;     // fy = fx (CALIB_FIX_ASPECT_RATIO with ratio 1)
  bool fix_principal_point = false;  // cx, cy at the image centre
  double huber_px = 0.0;             // > 0: Huber loss with this scale on every corner
  double outlier_sigma = 0.0;        // > 0: the outlier rule above, e.g. 5
  double view_outlier_ratio = 3.0;
  int max_iterations = 200;
  // Also run cv::calibrateCamera on the same corners and flags, for the
  // report (radtan only). Costs one OpenCV calibration.
  bool compare_with_opencv = true;
  bool Validate(std::string* error) const;
};

struct RejectedCorner {
  int view = 0;   // index into the input views
  int point = 0;  // index into the view's points
  double residual_px = 0.0;
};
struct RejectedView {
  int view = 0;
  double rms_px = 0.0;
};

struct CalibrationResult {
  CalibrationStatus status = CalibrationStatus::kSolverFailed;
  std::string message;
  CameraModel camera;
  double rms_px = 0.0;  // sqrt(sum |r|^2 / number of corners), as OpenCV reports it
  double opencv_rms_px = -1.0;  // calibrateCamera's on the same corners; < 0 when not run
  CameraModel opencv_camera;    // calibrateCamera's result when run
  // Views kept (indices into the input) and, per kept view, its RMS, pose and
  // the residual (projected - observed) of every kept corner, with the
  // indices of those corners in the input view.
  std::vector<int> used_views;
  std::vector<double> per_view_rms_px;
  std::vector<Rigid3d> cam_from_target;  // per kept view, mm
  std::vector<std::vector<int>> used_points;
  std::vector<std::vector<Eigen::Vector2d>> residuals_px;
  std::vector<RejectedCorner> rejected_corners;
  std::vector<RejectedView> rejected_views;
  double corner_sigma_px = 0.0;  // robust scale of the corner error (the rule above)
  // Names and 1-sigma of the parameters (fx, fy, cx, cy, then the
  // distortion; 0 for held ones), and their covariance, from the Jacobian at
  // the solution scaled by the residual variance; empty when unavailable.
  std::vector<std::string> parameter_names;
  std::vector<double> parameter_sigma;
  Eigen::MatrixXd parameter_covariance;
  // The joint covariance of the whole state: those parameters, then each kept
  // view's pose (angle-axis, translation in mm), in used_views order. The
  // projection-uncertainty map needs the poses' share.
  Eigen::MatrixXd state_covariance;
  std::string covariance_note;  // why either covariance is missing
  int iterations = 0;
  Termination termination = Termination::kNotRun;
  std::string termination_message;  // Ceres's summary message
  bool ok() const { return status == CalibrationStatus::kOk; }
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
  std::vector<double> train_rms_px, test_rms_px;         // per fold
  double train_rms_px_all = 0.0, test_rms_px_all = 0.0;  // over all corners of all folds
};
// Each view posed with `camera` fixed (the pose tools, refined, no gate):
// the RMS over all its corners. How a camera that no view was fitted with
// (a held-out fold, a prediction without images) does on real corners.
struct PosedViews {
  bool ok = false;
  std::string message;
  std::vector<double> per_view_rms_px;
  double rms_px = 0.0, sum_sq_px = 0.0;
  long points = 0;
};
PosedViews PoseViewsWithCamera(const CameraModel& camera,
                               const std::vector<CalibrationView>& views);

CrossValidation CrossValidateCalibration(const std::vector<CalibrationView>& views,
                                         int width_px, int height_px,
                                         const CalibrationOptions& options, int folds);

}  // namespace dockbench::calib

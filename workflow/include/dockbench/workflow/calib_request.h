// The options of an intrinsic calibration job (`dockbench calib-air`, the
// pinhole part of calib-water; Python's calibrate_images and
// calibrate_corners), typed, with one table (CalibOptionTable) that both
// front-ends make their flags and keywords of, as for pose
// (pose_request.h).
#pragma once

#include <set>
#include <string>

#include "dockbench/calib/calibrate.h"
#include "dockbench/calib/detect.h"
#include "dockbench/calib/water_calibration.h"
#include "dockbench/pose/camera.h"
#include "dockbench/workflow/option_table.h"

namespace dockbench::workflow {

// The parts of a calibration run an option acts in (OptionEntry::scope).
enum CalibScope : OptionScope {
  kTargetDetection = 1,   // finding the target in images (not for given corners)
  kCalibrationSolve = 2,  // the solver and its report
};

struct CalibOptions {
  // Detection.
  bool sector_based = false;  // findChessboardCornersSB
  int subpix_window = 11;     // cornerSubPix half window
  int subpix_iterations = 30;
  double subpix_epsilon = 1e-4;
  int charuco_min_corners = 8;
  // The solver.
  DistortionModel model = DistortionModel::kRadTan;  // radtan or fisheye
  bool fix_k3 = false, zero_tangent = false, fix_aspect_ratio = false,
       fix_principal_point = false;
  double huber_px = 0.0;       // 0: plain least squares
  double outlier_sigma = 0.0;  // 0: no corner or view rejection
  double view_outlier_ratio = 3.0;
  bool compare_with_opencv = true;  // cv::calibrateCamera on the same corners
  // The report.
  int folds = 0;  // k-fold cross-validation over views; 0: off
  double uncertainty_step_px = 20.0;
  double uncertainty_distance_m = 0.0;  // 0: points at infinity

  std::set<std::string> given;  // flags set through the table (ApplyOption)

  // false and *error naming the option (flag, or keyword with by_keyword):
  // out of range, or not for the model; for `scope`, an option given that
  // does not act there (a detection option for given corners).
  bool Validate(OptionScope scope, bool by_keyword, std::string* error) const;
};

const OptionTable<CalibOptions>& CalibOptionTable();

// The libraries' options (checked by CalibOptions::Validate first).
calib::DetectionOptions DetectionOptionsOf(const CalibOptions& options);
calib::CalibrationOptions CalibrationOptionsOf(const CalibOptions& options);
// Without target_path and images_source, which the caller knows.
calib::PinholeReportOptions PinholeReportOptionsOf(const CalibOptions& options);

}  // namespace dockbench::workflow

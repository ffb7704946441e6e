#include "dockbench/workflow/calib_request.h"

namespace dockbench::workflow {

namespace {

using Table = OptionTable<CalibOptions>;

void AddDetectionOptions(Table* t) {
  using O = CalibOptions;
  const OptionScope s = kTargetDetection;
  t->push_back(SwitchOption("--sb", "sector_based",
                            "findChessboardCornersSB instead of the classic detector",
                            &O::sector_based, true, s));
  t->push_back(FieldOption("--subpix-window", "subpix_window",
                           "cornerSubPix half window (11: a 23 x 23 window)",
                           &O::subpix_window, s));
  t->push_back(FieldOption("--subpix-iterations", "subpix_iterations",
                           "cornerSubPix iterations", &O::subpix_iterations, s));
  t->push_back(FieldOption("--subpix-eps", "subpix_epsilon",
                           "cornerSubPix termination epsilon", &O::subpix_epsilon, s));
  t->push_back(FieldOption("--charuco-min-corners", "charuco_min_corners",
                           "ChArUco: fewer corners and the view is unused",
                           &O::charuco_min_corners, s));
}

void AddSolverOptions(Table* t) {
  using O = CalibOptions;
  const OptionScope s = kCalibrationSolve;
  t->push_back(ChoiceOption(
      "--model", "model",
      "radtan (pinhole, k1 k2 p1 p2 k3) or fisheye (equidistant, k1..k4)", &O::model,
      {DistortionModel::kRadTan, DistortionModel::kFisheye}, DistortionModelName, s));
  t->push_back(SwitchOption("--fix-k3", "fix_k3", "Keep k3 at 0", &O::fix_k3, true, s));
  t->push_back(SwitchOption("--zero-tangent", "zero_tangent", "Keep p1 = p2 = 0",
                            &O::zero_tangent, true, s));
  t->push_back(SwitchOption("--fix-aspect-ratio", "fix_aspect_ratio", "fy = fx",
                            &O::fix_aspect_ratio, true, s));
  t->push_back(SwitchOption("--fix-principal-point", "fix_principal_point",
                            "cx, cy at the image centre", &O::fix_principal_point, true,
                            s));
  t->push_back(FieldOption(
      "--huber", "huber_px",
      "Huber loss with this scale (px) on every corner; 0: plain least squares",
      &O::huber_px, s));
  t->push_back(FieldOption(
      "--outlier-sigma", "outlier_sigma",
      "Drop corners beyond this many sigma of the robust corner error, then views above "
      "--view-outlier-ratio x the median view RMS, and solve again (0: off; e.g. 5)",
      &O::outlier_sigma, s));
  t->push_back(FieldOption("--view-outlier-ratio", "view_outlier_ratio",
                           "See --outlier-sigma", &O::view_outlier_ratio, s));
  t->push_back(SwitchOption(
      "--no-opencv-comparison", "compare_with_opencv",
      "Do not run cv::calibrateCamera on the same corners for the report's comparison",
      &O::compare_with_opencv, false, s));
  t->push_back(FieldOption("--folds", "folds",
                           "k-fold cross-validation over views (k >= 2; 0: off)",
                           &O::folds, s));
  t->push_back(FieldOption("--uncertainty-step", "uncertainty_step_px",
                           "Grid of the projection-uncertainty map (px)",
                           &O::uncertainty_step_px, s));
  t->push_back(
      FieldOption("--uncertainty-distance", "uncertainty_distance_m",
                  "Range (m) of the points the uncertainty map projects; 0: at infinity",
                  &O::uncertainty_distance_m, s));
}

Table MakeTable() {
  Table t;
  AddDetectionOptions(&t);
  AddSolverOptions(&t);
  return t;
}

}  // namespace

const OptionTable<CalibOptions>& CalibOptionTable() {
  static const Table table = MakeTable();
  return table;
}

bool CalibOptions::Validate(OptionScope scope, bool by_keyword,
                            std::string* error) const {
  const Table& table = CalibOptionTable();
  const auto name = [&](const char* flag) { return OptionName(table, flag, by_keyword); };
  const std::string other = GivenOptionNames(
      table, given, by_keyword,
      [&](const OptionEntry<CalibOptions>& e) { return (e.scope & scope) == 0; });
  if (!other.empty()) {
    *error = other + ": apply to finding the target in images, not to given corners";
    return false;
  }
  if (model == DistortionModel::kFisheye && (fix_k3 || zero_tangent)) {
    *error = name("--fix-k3") + " / " + name("--zero-tangent") +
             ": the fisheye model has neither";
    return false;
  }
  if (!(uncertainty_step_px >= 1.0 && uncertainty_step_px <= 1000.0)) {
    *error = name("--uncertainty-step") + ": must be in [1, 1000] px";
    return false;
  }
  if (!(uncertainty_distance_m >= 0.0 && uncertainty_distance_m <= 1e6)) {
    *error = name("--uncertainty-distance") + ": must be in [0, 1e6] m (0: at infinity)";
    return false;
  }
  if (folds < 0 || folds == 1) {
    *error = name("--folds") + ": 0 (off) or at least 2";
    return false;
  }
  std::string why;
  if ((scope & kTargetDetection) && !DetectionOptionsOf(*this).Validate(&why)) {
    *error = "detection options: " + why;
    return false;
  }
  if (!CalibrationOptionsOf(*this).Validate(&why)) {
    *error = "solver options: " + why;
    return false;
  }
  return true;
}

calib::DetectionOptions DetectionOptionsOf(const CalibOptions& a) {
  calib::DetectionOptions d;
  d.use_sector_based = a.sector_based;
  d.subpix_half_window = a.subpix_window;
  d.subpix_max_iterations = a.subpix_iterations;
  d.subpix_epsilon = a.subpix_epsilon;
  d.charuco_min_corners = a.charuco_min_corners;
  return d;
}

calib::CalibrationOptions CalibrationOptionsOf(const CalibOptions& a) {
  calib::CalibrationOptions o;
  o.model = a.model;
  o.fix_k3 = a.fix_k3;
  o.zero_tangent = a.zero_tangent;
  o.fix_aspect_ratio = a.fix_aspect_ratio;
  o.fix_principal_point = a.fix_principal_point;
  o.huber_px = a.huber_px;
  o.outlier_sigma = a.outlier_sigma;
  o.view_outlier_ratio = a.view_outlier_ratio;
  o.compare_with_opencv = a.compare_with_opencv;
  return o;
}

calib::PinholeReportOptions PinholeReportOptionsOf(const CalibOptions& a) {
  calib::PinholeReportOptions o;
  o.folds = a.folds;
  o.uncertainty_distance_mm = 1000.0 * a.uncertainty_distance_m;
  o.uncertainty_step_px = a.uncertainty_step_px;
  return o;
}

}  // namespace dockbench::workflow

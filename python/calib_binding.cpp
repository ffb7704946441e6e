// Calibration from Python: `calibrate_images` is `dockbench calib-air` on a
// folder or glob of images (the report's figures as a dict, the same JSON
// the command writes); `calibrate_corners` solves the same problem on
// corners a notebook already has (any detector, a simulation); both return
// the camera, the parameters' sigmas and covariance, the per-view figures and
// the projection-uncertainty map as an array.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "binding.h"
#include "dockbench/calib/calibrate.h"
#include "dockbench/calib/report.h"
#include "dockbench/calib/target.h"
#include "dockbench/calib/uncertainty.h"
#include "dockbench/calib/view_set.h"
#include "dockbench/calib/water_calibration.h"

using namespace pybind11::literals;

namespace dockbench::python {
namespace {

// The solver's and the report's options, under calib-air's flag names.
struct CalibrationArgs {
  std::string model = "radtan";
  bool fix_k3 = false, zero_tangent = false, fix_aspect_ratio = false,
       fix_principal_point = false;
  double huber_px = 0.0, outlier_sigma = 0.0, view_outlier_ratio = 3.0;
  bool compare_with_opencv = true;
  int folds = 0;
  double uncertainty_step_px = 20.0, uncertainty_distance_m = 0.0;
};

calib::CalibrationOptions SolverOptions(const CalibrationArgs& a) {
  calib::CalibrationOptions o;
  if (a.model == "radtan")
    o.model = DistortionModel::kRadTan;
  else if (a.model == "fisheye")
    o.model = DistortionModel::kFisheye;
  else
    Fail("model: unknown model '" + a.model + "' (radtan, fisheye)");
  o.fix_k3 = a.fix_k3;
  o.zero_tangent = a.zero_tangent;
  o.fix_aspect_ratio = a.fix_aspect_ratio;
  o.fix_principal_point = a.fix_principal_point;
  o.huber_px = a.huber_px;
  o.outlier_sigma = a.outlier_sigma;
  o.view_outlier_ratio = a.view_outlier_ratio;
  o.compare_with_opencv = a.compare_with_opencv;
  std::string error;
  if (!o.Validate(&error)) Fail(error);
  return o;
}

calib::PinholeReportOptions ReportOptions(const CalibrationArgs& a) {
  // The command line's ranges (calib-air --help).
  if (!(a.uncertainty_step_px >= 1.0 && a.uncertainty_step_px <= 1000.0))
    Fail("uncertainty_step_px: must be in [1, 1000]");
  if (!(a.uncertainty_distance_m >= 0.0 && a.uncertainty_distance_m <= 1e6))
    Fail("uncertainty_distance_m: must be in [0, 1e6] (0: at infinity)");
  if (a.folds < 0 || a.folds == 1) Fail("folds: 0 (off) or at least 2");
  calib::PinholeReportOptions o;
  o.folds = a.folds;
  o.uncertainty_step_px = a.uncertainty_step_px;
  o.uncertainty_distance_mm = 1000.0 * a.uncertainty_distance_m;
  return o;
}

py::dict UncertaintyDict(const calib::UncertaintyMap& u) {
  py::array_t<double> map(
      {static_cast<py::ssize_t>(u.rows), static_cast<py::ssize_t>(u.cols)});
  auto m = map.mutable_unchecked<2>();
  for (int r = 0; r < u.rows; ++r)
    for (int c = 0; c < u.cols; ++c) m(r, c) = u.At(c, r);
  py::array_t<double> u_px(u.cols), v_px(u.rows);
  for (int c = 0; c < u.cols; ++c) u_px.mutable_at(c) = c * u.step_px;
  for (int r = 0; r < u.rows; ++r) v_px.mutable_at(r) = r * u.step_px;
  return py::dict("ok"_a = u.ok, "message"_a = u.message, "sigma_px"_a = map,
                  "u_px"_a = u_px, "v_px"_a = v_px, "step_px"_a = u.step_px,
                  "distance_mm"_a = u.distance_mm, "min_px"_a = u.min_px,
                  "median_px"_a = u.median_px, "max_px"_a = u.max_px,
                  "centre_px"_a = u.centre_px);
}

// What both calls return: the figures of calib-air's report.
py::dict CalibrationDict(const calib::CalibrationReportInput& in,
                         const std::vector<calib::CalibrationView>& views) {
  const calib::CalibrationResult& r = in.result;
  std::vector<std::string> names;
  for (const auto& v : views) names.push_back(v.name);
  py::list rejected_corners, rejected_views;
  for (const auto& c : r.rejected_corners)
    rejected_corners.append(py::make_tuple(c.view, c.point, c.residual_px));
  for (const auto& v : r.rejected_views)
    rejected_views.append(py::make_tuple(v.view, v.rms_px));
  py::list cam_from_target;
  for (const auto& p : r.cam_from_target)
    cam_from_target.append(
        py::dict("R_cam_target"_a = p.rotation, "t_cam_target_mm"_a = p.translation));
  py::object cross_validation = py::none();
  if (in.cross_validation) {
    const calib::CrossValidation& x = *in.cross_validation;
    cross_validation = py::dict("folds"_a = x.folds, "train_rms_px"_a = x.train_rms_px,
                                "test_rms_px"_a = x.test_rms_px,
                                "train_rms_px_all"_a = x.train_rms_px_all,
                                "test_rms_px_all"_a = x.test_rms_px_all);
  }
  CameraModel camera = r.camera;
  camera.name = "calib-air";
  return py::dict(
      "camera"_a = camera, "rms_px"_a = r.rms_px,
      "opencv_rms_px"_a = r.opencv_rms_px >= 0.0 ? r.opencv_rms_px : kNaN,
      "opencv_camera"_a = r.opencv_rms_px >= 0.0 ? py::cast(r.opencv_camera) : py::none(),
      "views"_a = names, "used_views"_a = r.used_views,
      "per_view_rms_px"_a = r.per_view_rms_px, "cam_from_target"_a = cam_from_target,
      "parameter_names"_a = r.parameter_names, "parameter_sigma"_a = r.parameter_sigma,
      "parameter_covariance"_a = r.parameter_covariance,
      "covariance_note"_a = r.covariance_note, "corner_sigma_px"_a = r.corner_sigma_px,
      "rejected_corners"_a = rejected_corners, "rejected_views"_a = rejected_views,
      "iterations"_a = r.iterations, "cross_validation"_a = cross_validation,
      "uncertainty"_a = UncertaintyDict(in.uncertainty));
}

// Solves, then the report's extras (folds, map); the GIL is released for both.
calib::CalibrationReportInput Solve(const calib::ViewSet& views,
                                    const calib::CalibrationTarget& target,
                                    const calib::DetectionOptions& detection,
                                    const calib::CalibrationOptions& options,
                                    const calib::PinholeReportOptions& report) {
  calib::CalibrationReportInput in;
  std::string error;
  bool made = false;
  calib::CalibrationResult r;
  {
    py::gil_scoped_release release;
    r = calib::CalibrateCamera(views.views, views.width_px, views.height_px, options);
    if (r.ok())
      made = calib::MakePinholeReportInput(views, target, detection, options, r, report,
                                           &in, &error);
  }
  if (!r.ok()) throw std::runtime_error("calibration failed: " + r.message);
  if (!made) Fail("folds: " + error);
  return in;
}

py::dict CalibrateImages(const std::string& target_path, const std::string& images,
                         bool sector_based, int subpix_window, int charuco_min_corners,
                         const CalibrationArgs& args) {
  std::string error;
  const auto target = calib::ReadTargetFile(target_path, &error);
  if (!target) Fail(error);
  calib::ViewSetOptions options;
  options.detection.use_sector_based = sector_based;
  options.detection.subpix_half_window = subpix_window;
  options.detection.charuco_min_corners = charuco_min_corners;
  if (!options.detection.Validate(&error)) Fail(error);
  // Bad options before the detection's minutes.
  const calib::CalibrationOptions solver = SolverOptions(args);
  const calib::PinholeReportOptions report = ReportOptions(args);
  calib::ViewSet views;
  {
    py::gil_scoped_release release;
    views = calib::DetectViewsInImages(images, *target, options);
  }
  if (!views.ok()) Fail(views.message);
  calib::CalibrationReportInput in =
      Solve(views, *target, options.detection, solver, report);
  in.target_path = target_path;
  in.images_source = images;
  py::dict out = CalibrationDict(in, views.views);
  py::list detections;
  for (const auto& d : views.all)
    detections.append(py::dict("image"_a = d.image_path, "found"_a = d.found,
                               "corners"_a = d.corners_px.size(),
                               "message"_a = d.message));
  out["detections"] = detections;
  py::list object_points, image_points;
  for (const auto& v : views.views) {
    object_points.append(ArrayOfRows(v.object_points_mm));
    image_points.append(ArrayOfRows(v.image_points_px));
  }
  out["object_points_mm"] = object_points;
  out["image_points_px"] = image_points;
  out["report"] =
      py::module_::import("json").attr("loads")(calib::CalibrationReportJson(in));
  return out;
}

// Views from a notebook's corners: one (N, 3) target-frame array (mm, z = 0
// for a planar target) and one (N, 2) pixel array per view.
calib::ViewSet ViewsOf(const py::sequence& object_points_mm,
                       const py::sequence& image_points_px, int width_px, int height_px) {
  if (py::len(object_points_mm) != py::len(image_points_px))
    Fail("object_points_mm, image_points_px: " +
         std::to_string(py::len(object_points_mm)) + " views of object points, " +
         std::to_string(py::len(image_points_px)) + " of image points");
  constexpr std::size_t kMaxViews = 10000, kMaxPoints = 100000;
  if (py::len(object_points_mm) > kMaxViews)
    Fail("object_points_mm: more than " + std::to_string(kMaxViews) + " views");
  if (py::len(object_points_mm) < 3)
    Fail("object_points_mm: " + std::to_string(py::len(object_points_mm)) +
         " views; a calibration needs at least 3");
  CameraModel size_check = MakePinholeCamera(1.0, width_px, height_px);
  std::string error;
  if (!size_check.Validate(&error)) Fail("width_px, height_px: " + error);
  calib::ViewSet set;
  set.width_px = width_px;
  set.height_px = height_px;
  for (std::size_t i = 0; i < py::len(object_points_mm); ++i) {
    const std::string at = "[" + std::to_string(i) + "]";
    calib::CalibrationView v;
    v.name = "view " + std::to_string(i);
    v.object_points_mm = Rows<3>(object_points_mm[i], "object_points_mm" + at);
    v.image_points_px = Rows<2>(image_points_px[i], "image_points_px" + at);
    if (v.object_points_mm.size() != v.image_points_px.size())
      Fail("image_points_px" + at + ": " + std::to_string(v.image_points_px.size()) +
           " pixels for " + std::to_string(v.object_points_mm.size()) + " object points");
    if (v.object_points_mm.size() < 4 || v.object_points_mm.size() > kMaxPoints)
      Fail("object_points_mm" + at + ": " + std::to_string(v.object_points_mm.size()) +
           " points; a view needs 4 to " + std::to_string(kMaxPoints));
    for (std::size_t k = 0; k < v.image_points_px.size(); ++k)
      if (!size_check.InImage(v.image_points_px[k]))
        Fail("image_points_px" + at + ": row " + std::to_string(k) + " is outside the " +
             std::to_string(width_px) + "x" + std::to_string(height_px) + " image");
    calib::ViewDetection d;
    d.image_path = v.name;
    d.readable = d.found = true;
    d.width_px = width_px;
    d.height_px = height_px;
    d.corners_px = v.image_points_px;
    set.detection_of_view.push_back(static_cast<int>(set.all.size()));
    set.all.push_back(std::move(d));
    set.views.push_back(std::move(v));
  }
  return set;
}

py::dict CalibrateCorners(const py::sequence& object_points_mm,
                          const py::sequence& image_points_px, int width_px,
                          int height_px, const CalibrationArgs& args) {
  const calib::CalibrationOptions solver = SolverOptions(args);
  const calib::PinholeReportOptions report = ReportOptions(args);
  const calib::ViewSet views =
      ViewsOf(object_points_mm, image_points_px, width_px, height_px);
  calib::CalibrationTarget no_target;  // the report's target is not used here
  const calib::CalibrationReportInput in = Solve(views, no_target, {}, solver, report);
  return CalibrationDict(in, views.views);
}

}  // namespace

void BindCalibration(py::module_& m) {
  // The solver's options, under calib-air's flag names, after the inputs.
#define DOCKBENCH_CALIB_PARAMS                                                     \
  const std::string &model, bool fix_k3, bool zero_tangent, bool fix_aspect_ratio, \
      bool fix_principal_point, double huber_px, double outlier_sigma,             \
      double view_outlier_ratio, bool compare_with_opencv, int folds,              \
      double uncertainty_step_px, double uncertainty_distance_m
#define DOCKBENCH_CALIB_ARGS                                                      \
  CalibrationArgs {                                                               \
    model, fix_k3, zero_tangent, fix_aspect_ratio, fix_principal_point, huber_px, \
        outlier_sigma, view_outlier_ratio, compare_with_opencv, folds,            \
        uncertainty_step_px, uncertainty_distance_m                               \
  }
#define DOCKBENCH_CALIB_KWARGS                                                           \
  "model"_a = "radtan", "fix_k3"_a = false, "zero_tangent"_a = false,                    \
  "fix_aspect_ratio"_a = false, "fix_principal_point"_a = false, "huber_px"_a = 0.0,     \
  "outlier_sigma"_a = 0.0, "view_outlier_ratio"_a = 3.0, "compare_with_opencv"_a = true, \
  "folds"_a = 0, "uncertainty_step_px"_a = 20.0, "uncertainty_distance_m"_a = 0.0
  const std::string returns =
      "Returns a dict: camera (Camera), rms_px, opencv_rms_px and opencv_camera\n"
      "(cv::calibrateCamera on the same corners and flags; NaN / None when not run),\n"
      "views (names), used_views, per_view_rms_px, cam_from_target (per used view:\n"
      "R_cam_target, t_cam_target_mm), parameter_names, parameter_sigma,\n"
      "parameter_covariance, corner_sigma_px, rejected_corners [(view, point,\n"
      "residual_px)], rejected_views [(view, rms_px)], cross_validation (with folds),\n"
      "and uncertainty: the projection-uncertainty map (docs/calibration.md) as\n"
      "sigma_px (rows, cols; NaN where a pixel has no ray) over the grid u_px, v_px.\n"
      "Options as calib-air's flags: model (radtan, fisheye), fix_k3, zero_tangent,\n"
      "fix_aspect_ratio, fix_principal_point, huber_px, outlier_sigma,\n"
      "view_outlier_ratio, compare_with_opencv, folds, uncertainty_step_px,\n"
      "uncertainty_distance_m (0: points at infinity). ValueError on bad input,\n"
      "RuntimeError when the solver fails.";
  m.def(
      "calibrate_images",
      [](const std::string& target_path, const std::string& images, bool sector_based,
         int subpix_window, int charuco_min_corners, DOCKBENCH_CALIB_PARAMS) {
        return CalibrateImages(target_path, images, sector_based, subpix_window,
                               charuco_min_corners, DOCKBENCH_CALIB_ARGS);
      },
      "target_path"_a, "images"_a, py::kw_only(), "sector_based"_a = false,
      "subpix_window"_a = 11, "charuco_min_corners"_a = 8, DOCKBENCH_CALIB_KWARGS,
      ("`dockbench calib-air --target T --images I`: detect the target in a folder or\n"
       "glob of images and calibrate. Also detections (per image: found, corners,\n"
       "why not), object_points_mm and image_points_px (per view, for\n"
       "calibrate_corners) and report (the command's report.json as a dict).\n" +
       returns)
          .c_str());
  m.def(
      "calibrate_corners",
      [](const py::sequence& object_points_mm, const py::sequence& image_points_px,
         int width_px, int height_px, DOCKBENCH_CALIB_PARAMS) {
        return CalibrateCorners(object_points_mm, image_points_px, width_px, height_px,
                                DOCKBENCH_CALIB_ARGS);
      },
      "object_points_mm"_a, "image_points_px"_a, "width_px"_a, "height_px"_a,
      py::kw_only(), DOCKBENCH_CALIB_KWARGS,
      ("The same solver on corners you have: per view an (N, 3) array of target\n"
       "points (mm, the target's frame, z = 0 for a planar board) and an (N, 2) array\n"
       "of their pixels_px, at least 3 views. " +
       returns)
          .c_str());
#undef DOCKBENCH_CALIB_PARAMS
#undef DOCKBENCH_CALIB_ARGS
#undef DOCKBENCH_CALIB_KWARGS
}

}  // namespace dockbench::python

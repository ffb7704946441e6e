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
#include "dockbench/workflow/calib_request.h"
#include "option_keywords.h"

using namespace pybind11::literals;

namespace dockbench::python {
namespace {

// The options of the call's scope from its keywords (calib-air's table,
// workflow/calib_request.h), checked.
workflow::CalibOptions OptionsOf(const py::kwargs& kwargs, workflow::OptionScope scope,
                                 const char* function) {
  workflow::CalibOptions o;
  ApplyKeywords(workflow::CalibOptionTable(), scope, kwargs, function, &o);
  std::string error;
  if (!o.Validate(scope, true, &error)) Fail(error);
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
                         const workflow::CalibOptions& args) {
  std::string error;
  const auto target = calib::ReadTargetFile(target_path, &error);
  if (!target) Fail(error);
  calib::ViewSetOptions options;
  options.detection = workflow::DetectionOptionsOf(args);
  const calib::CalibrationOptions solver = workflow::CalibrationOptionsOf(args);
  const calib::PinholeReportOptions report = workflow::PinholeReportOptionsOf(args);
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
                          int height_px, const workflow::CalibOptions& args) {
  const calib::CalibrationOptions solver = workflow::CalibrationOptionsOf(args);
  const calib::PinholeReportOptions report = workflow::PinholeReportOptionsOf(args);
  const calib::ViewSet views =
      ViewsOf(object_points_mm, image_points_px, width_px, height_px);
  calib::CalibrationTarget no_target;  // the report's target is not used here
  const calib::CalibrationReportInput in = Solve(views, no_target, {}, solver, report);
  return CalibrationDict(in, views.views);
}

}  // namespace

void BindCalibration(py::module_& m) {
  const std::string returns =
      "Returns a dict: camera (Camera), rms_px, opencv_rms_px and opencv_camera\n"
      "(cv::calibrateCamera on the same corners and flags; NaN / None when not run),\n"
      "views (names), used_views, per_view_rms_px, cam_from_target (per used view:\n"
      "R_cam_target, t_cam_target_mm), parameter_names, parameter_sigma,\n"
      "parameter_covariance, corner_sigma_px, rejected_corners [(view, point,\n"
      "residual_px)], rejected_views [(view, rms_px)], cross_validation (with folds),\n"
      "and uncertainty: the projection-uncertainty map (docs/calibration.md) as\n"
      "sigma_px (rows, cols; NaN where a pixel has no ray) over the grid u_px, v_px.\n"
      "ValueError on bad input, RuntimeError when the solver fails. Options as\n"
      "calib-air's flags (None: the default):\n";
  using workflow::kCalibrationSolve;
  using workflow::kTargetDetection;
  m.def(
      "calibrate_images",
      [](const std::string& target_path, const std::string& images,
         const py::kwargs& kwargs) {
        return CalibrateImages(
            target_path, images,
            OptionsOf(kwargs, kTargetDetection | kCalibrationSolve, "calibrate_images"));
      },
      "target_path"_a, "images"_a,
      ("calibrate_images(target_path, images, **options): `dockbench calib-air\n"
       "--target T --images I`: detect the target in a folder or glob of images and\n"
       "calibrate. Also detections (per image: found, corners, why not),\n"
       "object_points_mm and image_points_px (per view, for calibrate_corners) and\n"
       "report (the command's report.json as a dict).\n" +
       returns +
       KeywordDoc(workflow::CalibOptionTable(), kTargetDetection | kCalibrationSolve))
          .c_str());
  m.def(
      "calibrate_corners",
      [](const py::sequence& object_points_mm, const py::sequence& image_points_px,
         int width_px, int height_px, const py::kwargs& kwargs) {
        return CalibrateCorners(
            object_points_mm, image_points_px, width_px, height_px,
            OptionsOf(kwargs, kCalibrationSolve, "calibrate_corners"));
      },
      "object_points_mm"_a, "image_points_px"_a, "width_px"_a, "height_px"_a,
      ("calibrate_corners(object_points_mm, image_points_px, width_px, height_px,\n"
       "**options): the same solver on corners you have: per view an (N, 3) array of\n"
       "target points (mm, the target's frame, z = 0 for a planar board) and an\n"
       "(N, 2) array of their pixels_px, at least 3 views. " +
       returns + KeywordDoc(workflow::CalibOptionTable(), kCalibrationSolve))
          .c_str());
}

}  // namespace dockbench::python

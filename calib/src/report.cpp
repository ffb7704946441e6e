#include "dockbench/calib/report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "dockbench/io/file_util.h"
#include "dockbench/io/json_text.h"
#include "dockbench/io/report_format.h"

namespace dockbench::calib {
namespace {

namespace fs = std::filesystem;
using io::report_format::Fixed;
using io::report_format::Number;

std::string Base(const std::string& path) {
  const fs::path p(path);
  return p.filename().empty() ? path : p.filename().string();
}

const std::string& ViewName(const CalibrationReportInput& in, int view) {
  return in.detections[in.detection_of_view[view]].image_path;
}

nlohmann::json CameraJson(const CameraModel& c) {
  return {{"model", DistortionModelName(c.distortion_model)},
          {"width", c.width_px},
          {"height", c.height_px},
          {"fx", Number(c.fx_px)},
          {"fy", Number(c.fy_px)},
          {"cx", Number(c.cx_px)},
          {"cy", Number(c.cy_px)},
          {"distortion", std::vector<double>(c.distortion.begin(),
                                             c.distortion.begin() + c.num_distortion)}};
}

// The calibration view of each detection, -1 for images without the target
// (the inverse of detection_of_view).
std::vector<int> ViewOfDetection(const CalibrationReportInput& in) {
  std::vector<int> view(in.detections.size(), -1);
  for (std::size_t v = 0; v < in.detection_of_view.size(); ++v)
    view[in.detection_of_view[v]] = static_cast<int>(v);
  return view;
}

double ParameterValue(const CameraModel& c, int i) {
  const double intrinsics[4] = {c.fx_px, c.fy_px, c.cx_px, c.cy_px};
  return i < 4 ? intrinsics[i] : c.distortion[i - 4];
}

}  // namespace

std::string CalibrationReportJson(const CalibrationReportInput& in) {
  const CalibrationResult& r = in.result;
  nlohmann::json j;
  j["title"] = in.title;
  j["target"] = {{"file", in.target_path},
                 {"type", TargetTypeName(in.target.type)},
                 {"counts", {in.target.cols, in.target.rows}},
                 {"square_mm", in.target.square_mm},
                 {"marker_mm", in.target.marker_mm},
                 {"dictionary", in.target.dictionary},
                 {"poses_up_to_quarter_turn", in.target.RotationAmbiguous()}};
  j["images"] = {{"source", in.images_source},
                 {"count", in.detections.size()},
                 {"views_used", r.used_views.size()}};
  j["detection"] = {{"sector_based", in.detection.use_sector_based},
                    {"subpix_half_window", in.detection.subpix_half_window},
                    {"subpix_max_iterations", in.detection.subpix_max_iterations},
                    {"subpix_epsilon", in.detection.subpix_epsilon},
                    {"charuco_min_corners", in.detection.charuco_min_corners}};
  const CalibrationOptions& o = in.options;
  j["solver"] = {{"model", DistortionModelName(o.model)},
                 {"fix_k3", o.fix_k3},
                 {"zero_tangent", o.zero_tangent},
                 {"fix_aspect_ratio", o.fix_aspect_ratio},
                 {"fix_principal_point", o.fix_principal_point},
                 {"huber_px", o.huber_px},
                 {"outlier_sigma", o.outlier_sigma},
                 {"view_outlier_ratio", o.view_outlier_ratio},
                 {"iterations", r.iterations},
                 {"termination", r.termination_message}};
  j["camera"] = CameraJson(r.camera);
  j["rms_px"] = Number(r.rms_px);
  j["corner_sigma_px"] = Number(r.corner_sigma_px);
  if (r.opencv_rms_px >= 0.0) {
    j["opencv"] = {{"rms_px", Number(r.opencv_rms_px)},
                   {"camera", CameraJson(r.opencv_camera)}};
  } else {
    j["opencv"] = nullptr;
  }
  nlohmann::json sigma = nlohmann::json::object();
  for (std::size_t i = 0; i < r.parameter_sigma.size(); ++i)
    sigma[r.parameter_names[i]] = Number(r.parameter_sigma[i]);
  j["parameter_sigma"] = sigma;
  nlohmann::json cov = nlohmann::json::array();
  for (int i = 0; i < r.parameter_covariance.rows(); ++i) {
    std::vector<double> row;
    for (int k = 0; k < r.parameter_covariance.cols(); ++k)
      row.push_back(r.parameter_covariance(i, k));
    cov.push_back(row);
  }
  j["parameter_covariance"] = {{"names", r.parameter_names}, {"matrix", cov}};
  nlohmann::json views = nlohmann::json::array();
  const std::vector<int> view_of_detection = ViewOfDetection(in);
  for (std::size_t d = 0; d < in.detections.size(); ++d) {
    const ViewDetection& det = in.detections[d];
    nlohmann::json e = {{"image", det.image_path},
                        {"found", det.found},
                        {"corners", det.corners_px.size()}};
    if (!det.found) e["message"] = det.message;
    const int v = view_of_detection[d];
    if (v >= 0) {
      const auto used = std::find(r.used_views.begin(), r.used_views.end(), v);
      if (used == r.used_views.end()) {
        e["status"] = "rejected";
      } else {
        const std::size_t k = used - r.used_views.begin();
        e["status"] = "used";
        e["rms_px"] = Number(r.per_view_rms_px[k]);
        e["corners_used"] = r.used_points[k].size();
        const Rigid3d& p = r.cam_from_target[k];
        e["t_cam_target_mm"] = {p.translation.x(), p.translation.y(), p.translation.z()};
        // Angle between the target's normal and the optical axis: views
        // tilted by tens of degrees are what fix the focal length.
        e["tilt_deg"] =
            std::acos(std::min(1.0, std::abs(p.rotation(2, 2)))) * 180.0 / M_PI;
        nlohmann::json res = nlohmann::json::array();
        for (std::size_t i = 0; i < r.residuals_px[k].size(); ++i)
          res.push_back(
              {r.used_points[k][i], r.residuals_px[k][i].x(), r.residuals_px[k][i].y()});
        e["residuals_px"] = res;  // [point index, du, dv]
      }
    }
    views.push_back(e);
  }
  j["views"] = views;
  nlohmann::json rc = nlohmann::json::array(), rv = nlohmann::json::array();
  for (const auto& c : r.rejected_corners)
    rc.push_back({{"image", ViewName(in, c.view)},
                  {"point", c.point},
                  {"residual_px", c.residual_px}});
  for (const auto& v : r.rejected_views)
    rv.push_back({{"image", ViewName(in, v.view)}, {"rms_px", v.rms_px}});
  j["rejected_corners"] = rc;
  j["rejected_views"] = rv;
  if (in.cross_validation) {
    const CrossValidation& cv = *in.cross_validation;
    j["cross_validation"] = {{"folds", cv.folds},
                             {"train_rms_px", cv.train_rms_px_all},
                             {"test_rms_px", cv.test_rms_px_all},
                             {"train_rms_px_per_fold", cv.train_rms_px},
                             {"test_rms_px_per_fold", cv.test_rms_px}};
  }
  if (in.uncertainty.ok) {
    const UncertaintyMap& u = in.uncertainty;
    nlohmann::json grid = nlohmann::json::array();
    for (double s : u.sigma_px) grid.push_back(Number(s));
    j["projection_uncertainty"] = {{"step_px", u.step_px},
                                   {"cols", u.cols},
                                   {"rows", u.rows},
                                   {"min_px", u.min_px},
                                   {"median_px", u.median_px},
                                   {"max_px", u.max_px},
                                   {"centre_px", Number(u.centre_px)},
                                   {"distance_mm", u.distance_mm},
                                   {"sigma_px", grid}};
  }
  return io::JsonText(j, 1) + "\n";
}

std::string CalibrationReportMarkdown(const CalibrationReportInput& in) {
  const CalibrationResult& r = in.result;
  std::ostringstream md;
  md << "# " << in.title << " report\n\n";
  md << "Target: " << TargetTypeName(in.target.type) << " " << in.target.cols << " x "
     << in.target.rows << " (" << Base(in.target_path)
     << "). Images: " << in.images_source << ", " << in.detections.size() << " read, "
     << in.detection_of_view.size() << " with the target, " << r.used_views.size()
     << " used.\n\n";
  if (in.target.RotationAmbiguous())
    md << "The board is square (" << in.target.cols << " x " << in.target.rows
       << "): it reads the same turned by 90 deg, so each view's corner order is "
          "consistent within the view "
          "(all the intrinsics need) but the views' poses below are defined only up to a "
          "quarter turn of the "
          "board about its normal.\n\n";
  md << "Model: " << DistortionModelName(in.options.model);
  if (in.options.fix_k3) md << ", k3 = 0";
  if (in.options.zero_tangent) md << ", p1 = p2 = 0";
  if (in.options.fix_aspect_ratio) md << ", fy = fx";
  if (in.options.fix_principal_point) md << ", principal point at the centre";
  if (in.options.huber_px > 0.0)
    md << ", Huber loss " << Fixed(in.options.huber_px, 2) << " px";
  md << ". Corners: "
     << (in.detection.use_sector_based ? "findChessboardCornersSB"
                                       : "classic + cornerSubPix")
     << " (window " << 2 * in.detection.subpix_half_window + 1 << ", eps "
     << in.detection.subpix_epsilon << ").\n\n";
  md << "## Camera\n\n| parameter | value | 1-sigma |";
  if (r.opencv_rms_px >= 0.0) md << " OpenCV |";
  md << "\n|---|---|---|" << (r.opencv_rms_px >= 0.0 ? "---|" : "") << "\n";
  for (std::size_t i = 0; i < r.parameter_names.size(); ++i) {
    const int digits = i < 4 ? 3 : 6;
    md << "| " << r.parameter_names[i] << " | "
       << Fixed(ParameterValue(r.camera, static_cast<int>(i)), digits) << " | "
       << (i < r.parameter_sigma.size() ? Fixed(r.parameter_sigma[i], digits) : "n/a")
       << " |";
    if (r.opencv_rms_px >= 0.0)
      md << " " << Fixed(ParameterValue(r.opencv_camera, static_cast<int>(i)), digits)
         << " |";
    md << "\n";
  }
  md << "| RMS (px) | " << Fixed(r.rms_px, 4) << " | |";
  if (r.opencv_rms_px >= 0.0) md << " " << Fixed(r.opencv_rms_px, 4) << " |";
  md << "\n\nCorner error scale (median |r| / 1.1774): " << Fixed(r.corner_sigma_px, 3)
     << " px.\n\n";
  if (in.cross_validation) {
    const CrossValidation& cv = *in.cross_validation;
    md << "## Cross-validation\n\n"
       << cv.folds << "-fold over views: training RMS " << Fixed(cv.train_rms_px_all, 4)
       << " px, held-out RMS " << Fixed(cv.test_rms_px_all, 4)
       << " px (held-out views posed with the fold's intrinsics fixed).\n\n";
  }
  if (in.uncertainty.ok) {
    const UncertaintyMap& u = in.uncertainty;
    md << "## Projection uncertainty\n\n1-sigma of where the calibration projects a "
          "point fixed in the targets' world ("
       << (u.distance_mm > 0.0 ? "at " + Fixed(u.distance_mm / 1000.0, 2) + " m"
                               : std::string("at infinity"))
       << "; views re-aligned as mrcal does), worst direction: " << Fixed(u.centre_px, 3)
       << " px at the principal point, median " << Fixed(u.median_px, 3) << " px, max "
       << Fixed(u.max_px, 3) << " px over the image (grid " << Fixed(u.step_px, 0)
       << " px). Where it is large the corners did not constrain the model.\n\n";
  }
  if (!in.uncertainty.ok && !in.uncertainty.message.empty())
    md << "## Projection uncertainty\n\nNot available: " << in.uncertainty.message
       << ".\n\n";
  md << "## Views\n\n| image | corners | used | RMS (px) | status "
        "|\n|---|---|---|---|---|\n";
  const std::vector<int> view_of_detection = ViewOfDetection(in);
  for (std::size_t d = 0; d < in.detections.size(); ++d) {
    const ViewDetection& det = in.detections[d];
    md << "| " << Base(det.image_path) << " | " << det.corners_px.size() << " | ";
    const int v = view_of_detection[d];
    const auto used = v < 0 ? r.used_views.end()
                            : std::find(r.used_views.begin(), r.used_views.end(), v);
    if (v < 0) {
      md << "0 | | " << det.message << " |\n";
    } else if (used == r.used_views.end()) {
      md << "0 | | rejected (outlier rule) |\n";
    } else {
      const std::size_t k = used - r.used_views.begin();
      md << r.used_points[k].size() << " | " << Fixed(r.per_view_rms_px[k], 4)
         << " | used |\n";
    }
  }
  if (in.options.outlier_sigma > 0.0) {
    md << "\n## Outliers\n\nRule: a corner with |r| > "
       << Fixed(in.options.outlier_sigma, 1)
       << " sigma is dropped, then a view with RMS > "
       << Fixed(in.options.view_outlier_ratio, 1)
       << " x the median view RMS; solved again until nothing changes. Dropped: "
       << r.rejected_corners.size() << " corners, " << r.rejected_views.size()
       << " views.\n\n";
    for (const auto& c : r.rejected_corners)
      md << "- corner " << c.point << " of " << Base(ViewName(in, c.view)) << ": "
         << Fixed(c.residual_px, 3) << " px\n";
    for (const auto& v : r.rejected_views)
      md << "- view " << Base(ViewName(in, v.view)) << ": RMS " << Fixed(v.rms_px, 3)
         << " px\n";
  }
  md << "\n## Plots\n\n![residuals](residuals.png) ![per-view RMS](per_view_rms.png)\n"
     << "![coverage](coverage.png) ![projection uncertainty](uncertainty.png)\n";
  return md.str();
}

namespace {

bool WritePlots(const std::string& dir, const CalibrationReportInput& in,
                std::string* error) {
  const CalibrationResult& r = in.result;
  const int w = r.camera.width_px, h = r.camera.height_px;
  std::ofstream corners(fs::path(dir) / "corners.dat"),
      bars(fs::path(dir) / "per_view.dat"), unc(fs::path(dir) / "uncertainty.dat"),
      rejected(fs::path(dir) / "rejected.dat");
  double max_residual = 1e-9;
  for (const auto& view : r.residuals_px)
    for (const auto& e : view) max_residual = std::max(max_residual, e.norm());
  // Residual vectors drawn so that the largest is 5 % of the image width.
  const double scale = 0.05 * w / max_residual;
  for (std::size_t k = 0; k < r.used_views.size(); ++k) {
    const int d = in.detection_of_view[r.used_views[k]];
    const ViewDetection& det = in.detections[d];
    for (std::size_t i = 0; i < r.residuals_px[k].size(); ++i) {
      const Eigen::Vector2d& p = det.corners_px[r.used_points[k][i]];
      corners << p.x() << " " << p.y() << " " << scale * r.residuals_px[k][i].x() << " "
              << scale * r.residuals_px[k][i].y() << "\n";
    }
    bars << k << " " << r.per_view_rms_px[k] << " \"" << Base(det.image_path) << "\"\n";
  }
  for (const auto& c : r.rejected_corners) {
    const ViewDetection& det = in.detections[in.detection_of_view[c.view]];
    const Eigen::Vector2d& p = det.corners_px[c.point];
    rejected << p.x() << " " << p.y() << "\n";
  }
  rejected << "-1e9 -1e9\n";  // gnuplot refuses an empty file
  if (in.uncertainty.ok)
    for (int j = 0; j < in.uncertainty.rows; ++j) {
      for (int i = 0; i < in.uncertainty.cols; ++i) {
        const double s = in.uncertainty.At(i, j);
        unc << i * in.uncertainty.step_px << " " << j * in.uncertainty.step_px << " "
            << (std::isfinite(s) ? s : 0.0) << "\n";
      }
      unc << "\n";
    }
  corners.close();
  bars.close();
  unc.close();
  rejected.close();
  std::ostringstream gp;
  gp << "set terminal pngcairo size 900,680 noenhanced\nset datafile missing 'nan'\n"
     << "set xrange [0:" << w << "]\nset yrange [" << h << ":0]\nset size ratio -1\n"
     << "set output 'residuals.png'\nset title 'residuals x " << Fixed(scale, 1) << "'\n"
     << "plot 'corners.dat' using 1:2:3:4 with vectors nohead lc rgb '#b22222' notitle\n"
     << "set output 'coverage.png'\nset title 'corners used (dots), dropped (crosses)'\n"
     << "plot 'corners.dat' using 1:2 with points pt 7 ps 0.3 lc rgb '#1f4e79' notitle, "
        "'rejected.dat' using 1:2 with points pt 2 ps 1.2 lc rgb '#b22222' notitle\n";
  if (in.uncertainty.ok)
    gp << "set output 'uncertainty.png'\nset title 'projection 1-sigma (px), worst "
          "direction'\n"
       << "set view map\nset cblabel 'px'\nsplot 'uncertainty.dat' using 1:2:3 with pm3d "
          "notitle\n";
  gp << "reset\nset terminal pngcairo size 900,500 noenhanced\nset output "
        "'per_view_rms.png'\n"
     << "set style fill solid 0.6\nset boxwidth 0.7\nset ylabel 'RMS (px)'\nset xtics "
        "rotate by 60 right\n"
     << "set yrange [0:*]\nplot 'per_view.dat' using 1:2:xtic(3) with boxes lc rgb "
        "'#1f4e79' notitle\n";
  std::ofstream(fs::path(dir) / "plots.gp") << gp.str();
  return io::RunGnuplot("gnuplot", dir, "plots.gp", error);
}

}  // namespace

bool FillCalibrationReport(const std::string& dir, const CalibrationReportInput& in,
                           bool plots, std::string* error) {
  std::ofstream(fs::path(dir) / "report.md") << CalibrationReportMarkdown(in);
  std::ofstream(fs::path(dir) / "report.json") << CalibrationReportJson(in);
  if (plots && io::ProgramOnPath("gnuplot")) {
    if (!WritePlots(dir, in, error)) return false;
    for (const char* f :
         {"corners.dat", "per_view.dat", "uncertainty.dat", "rejected.dat", "plots.gp"})
      fs::remove(fs::path(dir) / f);
  }
  return true;
}

bool WriteCalibrationReport(const std::string& out_dir, const CalibrationReportInput& in,
                            bool plots, std::string* error) {
  return io::WriteDirectoryAtomically(
      out_dir,
      [&](const std::string& staging, std::string* why) {
        return FillCalibrationReport(staging, in, plots, why);
      },
      error);
}

}  // namespace dockbench::calib

#include "dockbench/calib/water_report.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "dockbench/io/file_util.h"
#include "dockbench/io/json_text.h"
#include "dockbench/io/report_format.h"

namespace dockbench::calib {
namespace {

namespace fs = std::filesystem;
using io::report_format::Fixed;
using io::report_format::Number;

nlohmann::json WaterCameraJson(const CameraModel& c) {
  nlohmann::json j = {
      {"fx", c.fx_px},
      {"fy", c.fy_px},
      {"cx", c.cx_px},
      {"cy", c.cy_px},
      {"model", DistortionModelName(c.distortion_model)},
      {"distortion", std::vector<double>(c.distortion.begin(),
                                         c.distortion.begin() + c.num_distortion)}};
  if (c.flat_port) {
    const FlatPort& p = *c.flat_port;
    j["flat_port"] = {
        {"distance_mm", p.distance_mm},  {"tilt_x_deg", p.tilt_x_deg},
        {"tilt_y_deg", p.tilt_y_deg},    {"glass_thickness_mm", p.glass_thickness_mm},
        {"glass_index", p.glass_index},  {"water_index", p.water_index},
        {"inside_index", p.inside_index}};
  }
  if (c.dome_port) {
    const DomePort& p = *c.dome_port;
    j["dome_port"] = {
        {"inner_radius_mm", p.inner_radius_mm},
        {"outer_radius_mm", p.outer_radius_mm},
        {"glass_index", p.glass_index},
        {"water_index", p.water_index},
        {"inside_index", p.inside_index},
        {"camera_offset_mm",
         {p.camera_offset_mm.x(), p.camera_offset_mm.y(), p.camera_offset_mm.z()}}};
  }
  return j;
}

nlohmann::json CvJson(const CrossValidation& cv) {
  return {{"folds", cv.folds},
          {"train_rms_px", cv.train_rms_px_all},
          {"test_rms_px", cv.test_rms_px_all}};
}

std::string PortText(const io::PortDescription& d) {
  std::ostringstream s;
  if (d.dome) {
    const DomePort& p = *d.dome;
    s << "dome, radii " << Fixed(p.inner_radius_mm, 3) << " / "
      << Fixed(p.outer_radius_mm, 3) << " mm, shell n " << Fixed(p.glass_index, 3)
      << ", water n " << Fixed(p.water_index, 4) << ", camera offset ("
      << Fixed(p.camera_offset_mm.x(), 2) << ", " << Fixed(p.camera_offset_mm.y(), 2)
      << ", " << Fixed(p.camera_offset_mm.z(), 2) << ") mm";
    return s.str();
  }
  const FlatPort& p = *d.flat;
  s << "distance " << Fixed(p.distance_mm, 2) << " mm, tilt (" << Fixed(p.tilt_x_deg, 2)
    << ", " << Fixed(p.tilt_y_deg, 2) << ") deg, glass " << Fixed(p.glass_thickness_mm, 1)
    << " mm n " << Fixed(p.glass_index, 3) << ", water n " << Fixed(p.water_index, 4);
  return s.str();
}

// The nearest and farthest target origin of the views (m).
std::pair<double, double> ViewRangeM(const RefractiveResult& r) {
  double near_m = 1e300, far_m = 0.0;
  for (const auto& pose : r.cam_from_target) {
    near_m = std::min(near_m, pose.translation.norm() / 1000.0);
    far_m = std::max(far_m, pose.translation.norm() / 1000.0);
  }
  return {near_m, far_m};
}

}  // namespace

std::string WaterReportJson(const WaterReportInput& in) {
  nlohmann::json j;
  j["air"] = in.air_path;
  if (in.in_air) j["in_air_camera"] = WaterCameraJson(*in.in_air);
  if (!in.port_path.empty()) j["port_file"] = in.port_path;
  if (in.port_description) {
    CameraModel described;
    in.port_description->ApplyTo(&described);
    j["port_description"] =
        WaterCameraJson(described)[in.port_description->dome ? "dome_port" : "flat_port"];
    j["port_type"] = in.port_description->Kind();
  }
  nlohmann::json models = nlohmann::json::object();
  if (in.pinhole) {
    const CalibrationResult& r = in.pinhole->result;
    nlohmann::json m = {{"camera", WaterCameraJson(r.camera)},
                        {"rms_px", r.rms_px},
                        {"per_view_rms_px", r.per_view_rms_px}};
    nlohmann::json sigma = nlohmann::json::object();
    for (std::size_t i = 0; i < r.parameter_sigma.size(); ++i)
      sigma[r.parameter_names[i]] = Number(r.parameter_sigma[i]);
    m["parameter_sigma"] = sigma;
    if (in.pinhole->cross_validation)
      m["cross_validation"] = CvJson(*in.pinhole->cross_validation);
    models["pinhole"] = m;
  }
  if (in.refractive) {
    const RefractiveResult& r = *in.refractive;
    nlohmann::json m = {
        {"camera", WaterCameraJson(r.camera)},  {"rms_px", r.rms_px},
        {"per_view_rms_px", r.per_view_rms_px}, {"views", in.view_names},
        {"iterations", r.iterations},           {"termination", r.termination_message}};
    nlohmann::json sigma = nlohmann::json::object();
    for (std::size_t i = 0; i < r.parameter_sigma.size(); ++i)
      sigma[r.parameter_names[i]] = Number(r.parameter_sigma[i]);
    m["parameter_sigma"] = sigma;
    if (in.refractive_cv) m["cross_validation"] = CvJson(*in.refractive_cv);
    if (!r.cam_from_target.empty()) {
      const auto [near_m, far_m] = ViewRangeM(r);
      m["target_range_m"] = {near_m, far_m};
    }
    models["refractive"] = m;
  }
  if (in.predicted)
    models["predicted"] = {{"camera", WaterCameraJson(in.predicted->pinhole)},
                           {"fit_rms_px", in.predicted->rms_px}};
  j["models"] = models;
  nlohmann::json checks = nlohmann::json::array();
  for (const auto& c : in.checks) {
    nlohmann::json e = {{"name", c.name}, {"camera", WaterCameraJson(c.camera)}};
    if (c.vs_water.compared > 0)
      e["vs_water_pinhole"] = {{"rms_px", c.vs_water.rms_px},
                               {"max_px", c.vs_water.max_px},
                               {"aligning_rotation_deg", c.rotation_deg}};
    if (c.views_rms_px) e["water_views_rms_px"] = *c.views_rms_px;
    checks.push_back(e);
  }
  j["prediction_checks"] = checks;
  if (in.best_pinhole) {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& e : in.ranges)
      rows.push_back({{"range_m", e.range_mm / 1000.0},
                      {"rms_px", Number(e.rms_px)},
                      {"max_px", Number(e.max_px)},
                      {"position_error_mm", Number(e.position_error_mm)},
                      {"position_error_percent", Number(e.position_error_percent)},
                      {"rotation_error_deg", Number(e.rotation_error_deg)}});
    j["pinhole_error_by_range"] = {
        {"of", in.range_study_of},
        {"layout", in.layout_path},
        {"best_pinhole", WaterCameraJson(in.best_pinhole->pinhole)},
        {"fit_rms_px", in.best_pinhole->rms_px},
        {"rows", rows}};
  }
  return io::JsonText(j, 1) + "\n";
}

WaterModelVerdict JudgeWaterModels(const WaterReportInput& in) {
  WaterModelVerdict v;
  if (!in.pinhole || !in.refractive) return v;
  const bool held_out = in.pinhole->cross_validation &&
                        in.pinhole->cross_validation->ok && in.refractive_cv &&
                        in.refractive_cv->ok;
  const double pinhole = held_out ? in.pinhole->cross_validation->test_rms_px_all
                                  : in.pinhole->result.rms_px;
  const double port =
      held_out ? in.refractive_cv->test_rms_px_all : in.refractive->rms_px;
  const std::string which = held_out ? "held-out RMS" : "RMS";
  const std::string model = in.refractive->camera.flat_port ? "flat-port" : "dome-port";
  v.warn = port > 1.2 * pinhole && port > pinhole + 0.05;
  v.text = "the camera file (-o) holds the " + model + " model; the " + which +
           " favours the " +
           (port <= pinhole ? model + " model" : std::string("pinhole")) + " (" +
           Fixed(port, 4) + " px against the pinhole's " + Fixed(pinhole, 4) + " px)";
  if (v.warn)
    v.text +=
        ": the port model fits clearly worse, so the port file may describe "
        "another housing or medium; check it, or write the pinhole with --model "
        "pinhole";
  return v;
}

std::string WaterReportMarkdown(const WaterReportInput& in) {
  std::ostringstream md;
  md << "# calib-water report\n\n";
  if (in.in_air)
    md << "In-air calibration: " << in.air_path << " (fx " << Fixed(in.in_air->fx_px, 2)
       << ", k1 " << Fixed(in.in_air->distortion[0], 4) << ").\n";
  if (in.port_description)
    md << "Port description (" << in.port_path << "): " << PortText(*in.port_description)
       << ".\n";
  md << "\n## Models side by side\n\n| model | parameters | RMS (px) | held-out RMS (px) "
        "|\n|---|---|---|---|\n";
  if (in.pinhole) {
    const CalibrationResult& r = in.pinhole->result;
    md << "| 1. pinhole in water | fx " << Fixed(r.camera.fx_px, 2) << " +- "
       << (r.parameter_sigma.empty() ? "n/a" : Fixed(r.parameter_sigma[0], 2)) << ", cx "
       << Fixed(r.camera.cx_px, 1) << ", cy " << Fixed(r.camera.cy_px, 1) << ", k1 "
       << Fixed(r.camera.distortion[0], 4) << " (8 + 6 per view) | " << Fixed(r.rms_px, 4)
       << " | "
       << (in.pinhole->cross_validation
               ? Fixed(in.pinhole->cross_validation->test_rms_px_all, 4)
               : "n/a")
       << " |\n";
  }
  if (in.refractive) {
    const RefractiveResult& r = *in.refractive;
    auto sigma = [&](int i) {
      if (i >= static_cast<int>(r.parameter_sigma.size())) return std::string(" +- n/a");
      return r.parameter_sigma[i] > 0.0 ? " +- " + Fixed(r.parameter_sigma[i], 3)
                                        : std::string(" (held)");
    };
    if (r.camera.flat_port) {
      const FlatPort& p = *r.camera.flat_port;
      md << "| 2. flat port, in-air intrinsics | distance " << Fixed(p.distance_mm, 2)
         << sigma(0) << " mm, tilt (" << Fixed(p.tilt_x_deg, 2) << sigma(1) << ", "
         << Fixed(p.tilt_y_deg, 2) << sigma(2) << ") deg, water n "
         << Fixed(p.water_index, 4) << sigma(3);
    } else {
      const DomePort& p = *r.camera.dome_port;
      md << "| 2. dome port, in-air intrinsics | camera offset ("
         << Fixed(p.camera_offset_mm.x(), 2) << sigma(0) << ", "
         << Fixed(p.camera_offset_mm.y(), 2) << sigma(1) << ", "
         << Fixed(p.camera_offset_mm.z(), 2) << sigma(2) << ") mm, radii "
         << Fixed(p.inner_radius_mm, 3) << sigma(3) << " / "
         << Fixed(p.outer_radius_mm, 3) << sigma(4) << " mm, water n "
         << Fixed(p.water_index, 4) << sigma(5);
    }
    md << " | " << Fixed(r.rms_px, 4) << " | "
       << (in.refractive_cv ? Fixed(in.refractive_cv->test_rms_px_all, 4) : "n/a")
       << " |\n";
  }
  if (in.predicted)
    md << "| 3. predicted pinhole (no water images) | fx "
       << Fixed(in.predicted->pinhole.fx_px, 2) << ", k1 "
       << Fixed(in.predicted->pinhole.distortion[0], 4) << ", k2 "
       << Fixed(in.predicted->pinhole.distortion[1], 4)
       << " | (fit to the port model: " << Fixed(in.predicted->rms_px, 3) << ") | |\n";
  md << "\nHeld-out RMS: k-fold over views; each held-out view is posed with the fold's "
        "model fixed. A model "
        "earns its parameters when its held-out RMS is lower.\n";
  if (WaterModelVerdict v = JudgeWaterModels(in); !v.text.empty()) {
    if (!v.warn) v.text[0] = static_cast<char>(std::toupper(v.text[0]));
    md << "\n" << (v.warn ? "**Warning:** " : "") << v.text << ".\n";
  }
  if (in.refractive && !in.refractive->cam_from_target.empty()) {
    const auto [near_m, far_m] = ViewRangeM(*in.refractive);
    md << "The views show the target (its origin corner) at " << Fixed(near_m, 2)
       << " to " << Fixed(far_m, 2)
       << " m from the camera (model 2's poses): the ranges the water images speak "
          "for.\n";
  }
  if (in.pinhole && in.refractive) {
    // Per view, by name: the pinhole may have dropped views (outlier rule).
    std::map<std::string, double> pinhole_rms;
    const CalibrationResult& p = in.pinhole->result;
    for (std::size_t k = 0; k < p.used_views.size(); ++k)
      pinhole_rms[in.pinhole->detections[in.pinhole->detection_of_view[p.used_views[k]]]
                      .image_path] = p.per_view_rms_px[k];
    md << "\n| view | pinhole RMS (px) | "
       << (in.refractive->camera.dome_port ? "dome" : "flat")
       << " port RMS (px) |\n|---|---|---|\n";
    for (std::size_t i = 0;
         i < in.view_names.size() && i < in.refractive->per_view_rms_px.size(); ++i) {
      const auto it = pinhole_rms.find(in.view_names[i]);
      md << "| " << fs::path(in.view_names[i]).filename().string() << " | "
         << (it == pinhole_rms.end() ? std::string("dropped") : Fixed(it->second, 4))
         << " | " << Fixed(in.refractive->per_view_rms_px[i], 4) << " |\n";
    }
  }
  if (!in.checks.empty()) {
    md << "\n## Predictions against the in-water pinhole\n\nProjection difference over "
          "the image after the "
          "rotation that best aligns the two camera frames (mrcal's comparison); on the "
          "water views: each view "
          "posed with the prediction fixed, the RMS over its real corners:\n\n| "
          "prediction | fx | fy | cy | k1 | "
          "RMS (px) | max (px) | on the water views (px) "
          "|\n|---|---|---|---|---|---|---|---|\n";
    for (const auto& c : in.checks)
      md << "| " << c.name << " | " << Fixed(c.camera.fx_px, 2) << " | "
         << Fixed(c.camera.fy_px, 2) << " | " << Fixed(c.camera.cy_px, 2) << " | "
         << Fixed(c.camera.distortion[0], 4) << " | "
         << (c.vs_water.compared > 0 ? Fixed(c.vs_water.rms_px, 3) : "n/a") << " | "
         << (c.vs_water.compared > 0 ? Fixed(c.vs_water.max_px, 3) : "n/a") << " | "
         << (c.views_rms_px ? Fixed(*c.views_rms_px, 4) : "n/a") << " |\n";
  }
  if (in.best_pinhole) {
    md << "\n## How wrong a pinhole is, by range\n\nThe best pinhole of the "
       << in.range_study_of << " (fitted over the ranges below; fit RMS "
       << Fixed(in.best_pinhole->rms_px, 3)
       << " px) against the port model. Pose: the station";
    if (!in.layout_path.empty()) md << " (" << in.layout_path << ")";
    md << " head-on and off-axis, posed from the port's pixels with the pinhole; worst "
          "of the two (n/a: the "
          "station does not fit in the image at that range, or no layout was given).\n\n"
       << "| range (m) | RMS (px) | max (px) | position error (mm) | (% of range) | "
          "rotation error (deg) |\n"
       << "|---|---|---|---|---|---|\n";
    for (const auto& e : in.ranges)
      md << "| " << Fixed(e.range_mm / 1000.0, 1) << " | " << Fixed(e.rms_px, 3) << " | "
         << Fixed(e.max_px, 3) << " | " << Fixed(e.position_error_mm, 1) << " | "
         << Fixed(e.position_error_percent, 2) << " | " << Fixed(e.rotation_error_deg, 3)
         << " |\n";
  }
  if (in.pinhole)
    md << "\nModel 1's full diagnostics (residuals, coverage, uncertainty): "
          "pinhole/report.md.\n";
  return md.str();
}

bool FillWaterReport(const std::string& dir, const WaterReportInput& in, bool plots,
                     std::string* error) {
  std::ofstream(fs::path(dir) / "report.md") << WaterReportMarkdown(in);
  std::ofstream(fs::path(dir) / "report.json") << WaterReportJson(in);
  if (in.pinhole) {
    const fs::path sub = fs::path(dir) / "pinhole";
    fs::create_directories(sub);
    CalibrationReportInput pinhole = *in.pinhole;
    pinhole.title = "calib-water, model 1 (pinhole in water)";
    if (!FillCalibrationReport(sub.string(), pinhole, plots, error)) return false;
  }
  return true;
}

bool WriteWaterReport(const std::string& out_dir, const WaterReportInput& in, bool plots,
                      std::string* error) {
  return io::WriteDirectoryAtomically(
      out_dir,
      [&](const std::string& staging, std::string* why) {
        return FillWaterReport(staging, in, plots, why);
      },
      error);
}

}  // namespace dockbench::calib

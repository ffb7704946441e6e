// `dockbench calib-water`: underwater intrinsic calibration with three
// models side by side (pinhole in water, flat- or dome-port refractive on the
// in-air intrinsics, prediction from the in-air calibration and a port
// description).
#include <cmath>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>

#include "calib_detect.h"
#include "commands.h"
#include "dockbench/calib/water_calibration.h"
#include "dockbench/calib/water_report.h"
#include "dockbench/io/camera_io.h"
#include "dockbench/io/file_util.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/pose/layout.h"
#include "dockbench/workflow/calib_water_request.h"

namespace dockbench {
namespace {

struct WaterArgs : CalibFlags {
  std::string air_path, port_path, layout_path, output_path, pinhole_output,
      format = "ros", water_model;
  bool predict = false;
  workflow::WaterFitOptions fit;
};

std::string CameraYaml(const CameraModel& c, const std::string& format) {
  return format == "opencv" ? io::CameraToOpenCvYaml(c) : io::CameraToRosYaml(c);
}

// The in-air calibration and the port description, as --air and --port name
// them; the station's lights for the range table.
calib::WaterReportInput ReadWaterInputs(const WaterArgs& a,
                                        std::vector<Eigen::Vector3d>* landmarks,
                                        CommandContext* context) {
  std::string error;
  calib::WaterReportInput report;
  report.air_path = a.air_path;
  report.port_path = a.port_path;
  report.layout_path = a.layout_path;
  if (!a.air_path.empty()) {
    const auto air = io::ReadCameraFile(a.air_path, &error);
    if (!air) throw InputError(error);
    if (air->HasPort())
      throw InputError(a.air_path + ": has a " +
                       (air->flat_port ? "flat_port" : "dome_port") +
                       "; --air takes the in-air calibration");
    if (air->distortion_model == DistortionModel::kNone)
      throw InputError(
          a.air_path +
          ": no distortion model; --air takes a calibration (calib-air's output)");
    report.in_air = *air;
  }
  if (!a.port_path.empty()) {
    const auto port = io::ReadPortFile(a.port_path, &error);
    if (!port) throw InputError(error);
    report.port_description = *port;
  }
  if (!a.layout_path.empty()) {
    const auto layout = io::ReadLayoutFile(a.layout_path, &error);
    if (!layout) throw InputError(error);
    NoteLayoutUnits(*layout, a.layout_path, context);
    *landmarks = layout->Positions();
  }
  return report;
}

// The exit code is the status's outcome's (RaiseOutcome): a failed solve
// exit 1, folds that cannot be made or missing input exit 2.
[[noreturn]] void Raise(const calib::WaterCalibration& w, const std::string& prefix) {
  switch (w.status) {
    case calib::WaterCalibrationStatus::kPinholeFailed:
      RaiseOutcome(calib::OutcomeOf(w.status),
                   "calib-water: pinhole model failed: " + w.message);
    case calib::WaterCalibrationStatus::kRefractiveFailed:
      RaiseOutcome(calib::OutcomeOf(w.status),
                   "calib-water: refractive model failed: " + w.message);
    case calib::WaterCalibrationStatus::kCrossValidationFailed:
      RaiseOutcome(calib::OutcomeOf(w.status), "--folds: " + w.message);
    default:
      RaiseOutcome(calib::OutcomeOf(w.status), prefix + w.message);
  }
}

void RunPredict(const WaterArgs& a, const calib::WaterReportInput& report,
                const std::vector<Eigen::Vector3d>& landmarks, CommandOutputs* outputs) {
  std::string error;
  calib::WaterCalibrationOptions water;
  if (!workflow::WaterPredictOptionsOf(a.fit, landmarks, &water, &error))
    throw InputError(error);
  if (!report.in_air || !report.port_description)
    throw InputError(
        "--predict: needs --air (the in-air calibration) and --port (the port "
        "description)");
  if (!a.images.empty() || !a.video.empty())
    throw InputError("--predict: uses no images; drop --images / --video");
  const calib::WaterCalibration w = calib::PredictInWater(report, water);
  if (!w.ok()) Raise(w, "--predict: ");
  const CameraModel& out = w.camera;
  const calib::EquivalentPinhole& predicted = *w.report.predicted;
  if (!a.pinhole_output.empty())
    throw InputError("--pinhole-output: no pinhole is calibrated with --predict");
  if (!a.cache_path.empty()) throw InputError("--cache: --predict detects nothing");
  if (!a.report_dir.empty() &&
      !calib::FillWaterReport(outputs->StagingFolder(a.report_dir), w.report, !a.no_plots,
                              &error))
    throw InputError(error);
  if (!a.json_path.empty()) outputs->Stage(a.json_path, calib::WaterReportJson(w.report));
  outputs->Stage(a.output_path, CameraYaml(out, a.format));
  outputs->Commit();
  if (a.output_path != "-" && !a.output_path.empty())
    outputs->Notes() << "calib-water: predicted pinhole fx " << out.fx_px << ", fy "
                     << out.fy_px << ", k1 " << out.distortion[0] << " (fit RMS "
                     << predicted.rms_px << " px over " << a.fit.ranges_m.front() << "-"
                     << a.fit.ranges_m.back() << " m); wrote " << a.output_path << "\n";
}

// "calib-water: 25 of 25 views; pinhole RMS ... ; dome port RMS ...".
std::string FitSummary(const calib::ViewSet& d, const calib::WaterCalibration& w) {
  std::ostringstream line;
  line << "calib-water: " << d.views.size() << " of " << d.all.size() << " views";
  if (w.pinhole)
    line << "; pinhole RMS " << w.pinhole->rms_px << " px (fx " << w.pinhole->camera.fx_px
         << ")";
  const calib::WaterReportInput& report = w.report;
  if (report.refractive && report.refractive->camera.flat_port) {
    const FlatPort& p = *report.refractive->camera.flat_port;
    line << "; flat port RMS " << report.refractive->rms_px << " px (distance "
         << p.distance_mm << " mm, tilt " << p.tilt_x_deg << ", " << p.tilt_y_deg
         << " deg)";
  } else if (report.refractive) {
    const Eigen::Vector3d& o = report.refractive->camera.dome_port->camera_offset_mm;
    line << "; dome port RMS " << report.refractive->rms_px << " px (camera offset "
         << o.x() << ", " << o.y() << ", " << o.z() << " mm)";
  }
  return line.str();
}

void RunFit(const WaterArgs& a, const calib::WaterReportInput& inputs,
            const std::vector<Eigen::Vector3d>& landmarks, CommandOutputs* outputs,
            CommandContext* context) {
  std::string error;
  calib::WaterCalibrationOptions water;
  workflow::WaterFitOptions fit = a.fit;
  fit.pinhole_output = !a.pinhole_output.empty();
  if (!a.water_model.empty()) {
    const auto model = workflow::ParseWaterModelChoice(a.water_model);
    if (!model) throw InputError("--model: unknown model '" + a.water_model + "'");
    fit.model = *model;
  }
  if (!workflow::WaterFitOptionsOf(fit, inputs, a.options, landmarks, &water, &error))
    throw InputError(error);
  if (a.target_path.empty())
    throw InputError("--target: required with images (or use --predict)");
  const auto target = calib::ReadTargetFile(a.target_path, &error);
  if (!target) throw InputError(error);
  const DetectionSource input = DetectionSourceOf(a, "calib-water");
  // Checked with the fit's options (WaterFitOptionsOf).
  const calib::DetectionOptions detection = workflow::DetectionOptionsOf(a.options);
  const calib::ViewSet d = DetectViews(input, *target, detection, context);
  if (inputs.in_air &&
      (inputs.in_air->width_px != d.width_px || inputs.in_air->height_px != d.height_px))
    throw InputError(a.air_path + ": the in-air calibration is " +
                     std::to_string(inputs.in_air->width_px) + " x " +
                     std::to_string(inputs.in_air->height_px) + ", the water images " +
                     std::to_string(d.width_px) + " x " + std::to_string(d.height_px));
  const calib::WaterCalibration w =
      calib::CalibrateInWater(inputs, d, *target, detection, water);
  if (!w.ok()) Raise(w, "");
  if (!a.pinhole_output.empty()) {
    CameraModel p = w.pinhole->camera;
    p.name = "calib-water-pinhole";
    outputs->Stage(a.pinhole_output, CameraYaml(p, a.format));
  }
  if (!a.report_dir.empty() &&
      !calib::FillWaterReport(outputs->StagingFolder(a.report_dir), w.report, !a.no_plots,
                              &error))
    throw InputError(error);
  if (!a.json_path.empty()) outputs->Stage(a.json_path, calib::WaterReportJson(w.report));
  if (!a.cache_path.empty()) outputs->Stage(a.cache_path, d.cache_json);
  outputs->Stage(a.output_path, CameraYaml(w.camera, a.format));
  outputs->Commit();
  if (const calib::WaterModelVerdict v = calib::JudgeWaterModels(w.report); v.warn)
    *context->err << "calib-water: warning: " << v.text << "\n";
  if (a.output_path == "-" || a.output_path.empty()) return;
  outputs->Notes() << FitSummary(d, w) << "; wrote " << a.output_path << "\n";
}

void RunCalibWater(const WaterArgs& a, CommandContext* context) {
  CommandOutputs outputs("calib-water", context);
  DeclareCalibOutputs(a, &outputs);
  outputs.Input(a.air_path).Input(a.port_path).Input(a.layout_path);
  outputs.File(a.output_path, "-o").File(a.pinhole_output, "--pinhole-output").Check();
  std::vector<Eigen::Vector3d> landmarks;
  const calib::WaterReportInput inputs = ReadWaterInputs(a, &landmarks, context);
  if (a.predict)
    RunPredict(a, inputs, landmarks, &outputs);
  else
    RunFit(a, inputs, landmarks, &outputs, context);
}

}  // namespace

void AddCalibWaterCommand(CLI::App& app, CommandContext* context) {
  auto args = std::make_shared<WaterArgs>();
  CLI::App* cmd = app.add_subcommand(
      "calib-water",
      "Underwater calibration: pinhole in water, flat- or dome-port refractive model on "
      "the in-air intrinsics, "
      "and the prediction from in-air intrinsics and a port description, side by side");
  AddCalibFlags(cmd, args, false, true);
  AddOverwriteFlag(cmd, context);
  cmd->add_option(
      "--air", args->air_path,
      "In-air calibration (calib-air's output): the refractive model keeps it");
  cmd->add_option("--port", args->port_path,
                  "Port description YAML: flat (distance_mm, tilt_x_deg, tilt_y_deg, "
                  "glass_thickness_mm, "
                  "glass_index) or type: dome (inner_radius_mm, outer_radius_mm or "
                  "thickness_mm, glass_index, "
                  "camera_offset_mm), with water_index or water: {salinity_ppt, "
                  "temperature_c, wavelength_nm}: "
                  "the refractive start and the prediction");
  CLI::Option* model =
      cmd->add_option("--model", args->water_model,
                      "pinhole, refractive or both (default: both with --air)")
          ->check(CLI::IsMember({"pinhole", "refractive", "both"}));
  CLI::Option* predict =
      cmd->add_flag(
             "--predict", args->predict,
             "No images: predict the in-water pinhole from --air and --port, and its "
             "error by range")
          ->excludes(model);
  // The fit's options mean nothing to --predict, which fits nothing: refused
  // by name rather than ignored.
  cmd->add_flag("--estimate-index", args->fit.estimate_index,
                "Refractive: estimate the water index too")
      ->excludes(predict);
  cmd->add_flag("--hold-distance", args->fit.hold_distance,
                "Refractive: keep the port distance of --port")
      ->excludes(predict);
  cmd->add_flag("--hold-tilt", args->fit.hold_tilt,
                "Refractive: keep the port tilt of --port")
      ->excludes(predict);
  cmd->add_flag("--hold-offset", args->fit.hold_offset,
                "Dome: keep the camera offset of --port (default: estimate it)")
      ->excludes(predict);
  cmd->add_option(
         "--radius-tolerance", args->fit.radius_tolerance_mm,
         "Dome: estimate both radii within +- this many mm of --port's (default 0: held)")
      ->check(CLI::Range(0.0, 1000.0))
      ->excludes(predict);
  cmd->add_option(
      "--layout", args->layout_path,
      "Station layout: the range table adds the pose error a pinhole model gives");
  cmd->add_option("--ranges", args->fit.ranges_m,
                  "Ranges (m) of the pinhole-error table (default 1,2,3,5,8,12,15)")
      ->delimiter(',');
  cmd->add_option("-o,--output", args->output_path,
                  "Camera file: the refractive model (in-air intrinsics + flat_port or "
                  "dome_port) when it ran, else "
                  "the pinhole")
      ->required();
  cmd->add_option("--pinhole-output", args->pinhole_output,
                  "Also write the pinhole model's camera file");
  cmd->add_option("--format", args->format, "ros (camera_info) or opencv (FileStorage)")
      ->check(CLI::IsMember({"ros", "opencv"}));
  cmd->callback([args, context]() { RunCalibWater(*args, context); });
}

}  // namespace dockbench

// `dockbench calib-air`: intrinsic calibration from images of a target.
#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <sstream>

#include "calib_detect.h"
#include "commands.h"
#include "dockbench/calib/calibrate.h"
#include "dockbench/calib/compare.h"
#include "dockbench/calib/detect.h"
#include "dockbench/calib/detection_cache.h"
#include "dockbench/calib/report.h"
#include "dockbench/calib/target.h"
#include "dockbench/calib/uncertainty.h"
#include "dockbench/io/camera_io.h"
#include "dockbench/io/file_util.h"
#include "dockbench/io/json_text.h"
#include "outputs.h"

namespace dockbench {
namespace {

struct CalibArgs : CalibFlags {
  std::string output_path, format = "ros";
};

void RunCalibAir(const CalibArgs& a, CommandContext* context) {
  CommandOutputs outputs("calib-air", context);
  DeclareCalibOutputs(a, &outputs);
  outputs.File(a.output_path, "-o").Check();
  std::string error;
  const auto target = calib::ReadTargetFile(a.target_path, &error);
  if (!target) throw InputError(error);
  const DetectionSource input = DetectionSourceOf(a, "calib-air");
  CheckCalibOptions(a);
  const calib::DetectionOptions detection = workflow::DetectionOptionsOf(a.options);
  const calib::CalibrationOptions options = workflow::CalibrationOptionsOf(a.options);
  const calib::ViewSet d = DetectViews(input, *target, detection, context);

  const calib::CalibrationResult r =
      calib::CalibrateCamera(d.views, d.width_px, d.height_px, options);
  if (!r.ok())
    RaiseOutcome(calib::OutcomeOf(r.status), "calibration failed: " + r.message);
  const calib::CalibrationReportInput report =
      PinholeReportInput(a, *target, detection, options, d, r);
  CameraModel camera = r.camera;
  camera.name = "calib-air";
  const std::string yaml =
      a.format == "opencv" ? io::CameraToOpenCvYaml(camera) : io::CameraToRosYaml(camera);
  if (!a.report_dir.empty() &&
      !calib::FillCalibrationReport(outputs.StagingFolder(a.report_dir), report,
                                    !a.no_plots, &error))
    throw InputError(error);
  if (!a.json_path.empty())
    outputs.Stage(a.json_path, calib::CalibrationReportJson(report));
  if (!a.cache_path.empty()) outputs.Stage(a.cache_path, d.cache_json);
  outputs.Stage(a.output_path, yaml);
  outputs.Commit();
  if (a.output_path == "-" || a.output_path.empty()) return;
  std::ostringstream line;
  line << "calib-air: " << r.used_views.size() << " of " << d.all.size() << " views";
  if (d.cached > 0) line << " (" << d.cached << " detections from the cache)";
  line << ", RMS " << r.rms_px << " px";
  if (r.opencv_rms_px >= 0.0) line << " (OpenCV " << r.opencv_rms_px << " px)";
  line << "; fx " << camera.fx_px << ", fy " << camera.fy_px << ", cx " << camera.cx_px
       << ", cy " << camera.cy_px;
  if (!r.rejected_corners.empty() || !r.rejected_views.empty())
    line << "; dropped " << r.rejected_corners.size() << " corners, "
         << r.rejected_views.size() << " views";
  outputs.Notes() << line.str() << "; wrote " << a.output_path << "\n";
  if (report.cross_validation)
    outputs.Notes() << "calib-air: " << report.cross_validation->folds
                    << "-fold cross-validation: train RMS "
                    << report.cross_validation->train_rms_px_all << " px, held-out RMS "
                    << report.cross_validation->test_rms_px_all << " px\n";
}

}  // namespace

void AddCalibCommand(CLI::App& app, CommandContext* context) {
  auto args = std::make_shared<CalibArgs>();
  CLI::App* cmd =
      app.add_subcommand("calib-air",
                         "In-air intrinsic calibration from images of a chessboard, "
                         "circle grid or ChArUco board (OpenCV start, "
                         "Ceres refinement, report)");
  AddCalibFlags(cmd, args, true, false);
  AddOverwriteFlag(cmd, context);
  cmd->add_option("-o,--output", args->output_path,
                  "Camera file to write ('-' for stdout)")
      ->required();
  cmd->add_option("--format", args->format, "ros (camera_info) or opencv (FileStorage)")
      ->check(CLI::IsMember({"ros", "opencv"}));
  cmd->callback([args, context]() { RunCalibAir(*args, context); });

  auto compare = std::make_shared<std::array<std::string, 2>>();
  auto step = std::make_shared<double>(20.0);
  auto json = std::make_shared<bool>(false);
  CLI::App* cmp = app.add_subcommand(
      "calib-compare",
      "Difference in projection (px) between two calibrations over the image");
  cmp->add_option("first", (*compare)[0], "Camera file A")->required();
  cmp->add_option("second", (*compare)[1], "Camera file B")->required();
  cmp->add_option("--step", *step, "Grid spacing (px)")->check(CLI::PositiveNumber);
  cmp->add_flag("--json", *json,
                "The figures as one JSON object instead of the summary lines");
  cmp->callback([compare, step, json, context]() {
    std::string error;
    const auto a = io::ReadCameraFile((*compare)[0], &error);
    if (!a) throw InputError(error);
    const auto b = io::ReadCameraFile((*compare)[1], &error);
    if (!b) throw InputError(error);
    const calib::ProjectionDifference d = calib::CompareProjections(*a, *b, *step);
    if (d.compared == 0)
      throw InputError((*compare)[0] + " vs " + (*compare)[1] + ": " + d.message);
    double rotation_deg = 0.0;
    const calib::ProjectionDifference aligned =
        calib::CompareProjectionsAligned(*a, *b, *step, &rotation_deg);
    if (*json) {
      nlohmann::json j = {
          {"first", (*compare)[0]},       {"second", (*compare)[1]},
          {"grid_points", d.grid_points}, {"compared", d.compared},
          {"mean_px", d.mean_px},         {"rms_px", d.rms_px},
          {"max_px", d.max_px},           {"max_at_px", {d.max_at_u_px, d.max_at_v_px}}};
      if (aligned.compared > 0)
        j["aligned"] = {{"rotation_deg", rotation_deg},
                        {"mean_px", aligned.mean_px},
                        {"rms_px", aligned.rms_px},
                        {"max_px", aligned.max_px},
                        {"max_at_px", {aligned.max_at_u_px, aligned.max_at_v_px}}};
      *context->out << io::JsonText(j) << "\n";
      return;
    }
    // What a person reads first: how far apart the two put a pixel, the worst
    // place, and how much of it a small rotation of the camera frame explains.
    std::ostringstream s;
    s.precision(3);
    s << "calib-compare: " << (*compare)[0] << " vs " << (*compare)[1] << ", "
      << d.compared << " of " << d.grid_points << " grid points (" << *step
      << " px step)\n"
      << "  projection difference: mean " << d.mean_px << " px, RMS " << d.rms_px
      << " px, max " << d.max_px << " px at (" << d.max_at_u_px << ", " << d.max_at_v_px
      << ")\n";
    if (aligned.compared > 0)
      s << "  after the best rotation of the camera frame (" << rotation_deg
        << " deg, which every pose absorbs): mean " << aligned.mean_px << " px, RMS "
        << aligned.rms_px << " px, max " << aligned.max_px << " px at ("
        << aligned.max_at_u_px << ", " << aligned.max_at_v_px << ")\n";
    *context->out << s.str();
  });
}

}  // namespace dockbench

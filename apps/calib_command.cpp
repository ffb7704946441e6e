// `dockbench calib-air`: intrinsic calibration from images of a target.
#include <array>
#include <optional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include <unistd.h>

#include "commands.h"
#include "frame_source.h"
#include "dockbench/calib/detection_cache.h"
#include "dockbench/calib/report.h"
#include "dockbench/calib/uncertainty.h"
#include "dockbench/calib/calibrate.h"
#include "dockbench/calib/compare.h"
#include "dockbench/calib/detect.h"
#include "dockbench/calib/target.h"
#include "dockbench/pose/camera_io.h"
#include "dockbench/pose/file_util.h"

namespace dockbench {
namespace {

struct CalibArgs {
  std::string target_path, images, video, output_path, report_dir, json_path, cache_path, format = "ros";
  std::string model = "radtan";
  bool fix_k3 = false, zero_tangent = false, fix_aspect_ratio = false, fix_principal_point = false;
  bool sector_based = false, quiet = false, no_plots = false;
  int subpix_window = 11, subpix_iterations = 30, folds = 0, frame_stride = 1, charuco_min_corners = 8;
  double subpix_epsilon = 1e-4, huber_px = 0.0, outlier_sigma = 0.0, view_outlier_ratio = 3.0;
  double uncertainty_step_px = 20.0, uncertainty_distance_m = 0.0;
};

// The detections of every image or frame, the views with the target, and
// the image size they share.
struct Detections {
  std::vector<ViewDetection> all;
  std::vector<CalibrationView> views;
  std::vector<int> detection_of_view;
  int width = 0, height = 0;
  int cached = 0;
};

void AddDetection(ViewDetection d, const CalibrationTarget& target, Detections* out) {
  if (out->width == 0) {
    out->width = d.width_px;
    out->height = d.height_px;
  } else if (d.width_px != out->width || d.height_px != out->height) {
    throw InputError(d.image_path + ": image is " + std::to_string(d.width_px) + " x " + std::to_string(d.height_px) +
                     ", the others " + std::to_string(out->width) + " x " + std::to_string(out->height));
  }
  if (d.found) {
    out->views.push_back(ViewFromDetection(d, target));
    out->detection_of_view.push_back(static_cast<int>(out->all.size()));
  }
  out->all.push_back(std::move(d));
}

Detections Detect(const CalibArgs& a, const CalibrationTarget& target, const DetectionOptions& options,
                  const std::string& source, CommandContext* context) {
  std::string note;
  DetectionCache cache;
  if (!a.cache_path.empty()) {
    cache = DetectionCache::Load(a.cache_path, DetectionSettingsKey(target, options), &note);
    if (!note.empty() && !a.quiet) *context->err << "calib-air: " << note << "\n";
  }
  const bool progress = !a.quiet && ::isatty(STDERR_FILENO);
  Detections out;
  if (!a.video.empty()) {
    FrameSource frames("", "", a.video, a.frame_stride);
    const std::string stamp = FileStamp(a.video);
    std::string id, error;
    cv::Mat frame;
    while (frames.Next(&id, &frame, &error)) {
      if (progress) *context->err << "\rcalib-air: " << id << std::flush;
      std::optional<ViewDetection> d = cache.Find(id, stamp, target.NumPoints());
      if (d) {
        ++out.cached;
      } else {
        d = DetectTargetInImage(frame, id, target, options);
        cache.Store(id, stamp, *d);
      }
      if (!d->readable) throw InputError(id + ": " + d->message);
      AddDetection(std::move(*d), target, &out);
    }
    if (out.all.empty()) throw InputError(a.video + ": no frame could be decoded");
  } else {
    const std::vector<std::string> images = ListImages(a.images);
    if (images.empty()) throw InputError(a.images + ": no images (png, jpg, bmp, tif, pgm, ppm) found");
    for (std::size_t i = 0; i < images.size(); ++i) {
      if (progress) *context->err << "\rcalib-air: detecting " << i + 1 << "/" << images.size() << std::flush;
      const std::string stamp = FileStamp(images[i]);
      std::optional<ViewDetection> d = cache.Find(images[i], stamp, target.NumPoints());
      if (d) {
        ++out.cached;
      } else {
        d = DetectTarget(images[i], target, options);
        if (d->readable) cache.Store(images[i], stamp, *d);
      }
      if (!d->readable) throw InputError(images[i] + ": " + d->message);
      AddDetection(std::move(*d), target, &out);
    }
  }
  if (progress) *context->err << "\n";
  std::string error;
  if (!a.cache_path.empty() && !cache.Save(a.cache_path, &error)) throw InputError(error);
  if (out.views.empty())
    throw InputError(source + ": the target (" + std::string(TargetTypeName(target.type)) + " " +
                     std::to_string(target.cols) + " x " + std::to_string(target.rows) + ") was found in none of " +
                     std::to_string(out.all.size()) + " images");
  if (out.views.size() < 3)
    throw InputError(source + ": the target was found in only " + std::to_string(out.views.size()) + " of " +
                     std::to_string(out.all.size()) + " images; calibration needs at least 3");
  return out;
}

void RunCalibAir(const CalibArgs& a, CommandContext* context) {
  std::string error;
  const auto target = ReadTargetFile(a.target_path, &error);
  if (!target) throw InputError(error);
  if (a.images.empty() == a.video.empty()) throw InputError("give exactly one of --images and --video");
  if (a.frame_stride < 1) throw InputError("--frame-stride: must be at least 1");
  DetectionOptions detection;
  detection.use_sector_based = a.sector_based;
  detection.subpix_half_window = a.subpix_window;
  detection.subpix_max_iterations = a.subpix_iterations;
  detection.subpix_epsilon = a.subpix_epsilon;
  detection.charuco_min_corners = a.charuco_min_corners;
  if (!detection.Validate(&error)) throw InputError("detection options: " + error);
  CalibrationOptions options;
  options.model = a.model == "fisheye" ? DistortionModel::kFisheye : DistortionModel::kRadTan;
  options.fix_k3 = a.fix_k3;
  options.zero_tangent = a.zero_tangent;
  options.fix_aspect_ratio = a.fix_aspect_ratio;
  options.fix_principal_point = a.fix_principal_point;
  options.huber_px = a.huber_px;
  options.outlier_sigma = a.outlier_sigma;
  options.view_outlier_ratio = a.view_outlier_ratio;
  if (!options.Validate(&error)) throw InputError("solver options: " + error);
  if (options.model == DistortionModel::kFisheye && (a.fix_k3 || a.zero_tangent))
    throw InputError("--fix-k3 / --zero-tangent: the fisheye model has neither");
  const std::string source = a.video.empty() ? a.images : a.video;
  const Detections d = Detect(a, *target, detection, source, context);

  const CalibrationResult r = CalibrateCamera(d.views, d.width, d.height, options);
  if (!r.ok()) {
    *context->err << "dockbench: calibration failed: " << r.message << "\n";
    context->exit_code = 1;
    return;
  }
  CalibrationReportInput report;
  report.target_path = a.target_path;
  report.images_source = source;
  report.target = *target;
  report.detection = detection;
  report.options = options;
  report.detections = d.all;
  report.detection_of_view = d.detection_of_view;
  report.result = r;
  if (a.folds != 0) {
    report.cross_validation = CrossValidateCalibration(d.views, d.width, d.height, options, a.folds);
    if (!report.cross_validation->ok) throw InputError("--folds: " + report.cross_validation->message);
  }
  report.uncertainty = ProjectionUncertaintyMap(r.camera, r.cam_from_target, r.state_covariance,
                                                1000.0 * a.uncertainty_distance_m, a.uncertainty_step_px);
  CameraModel camera = r.camera;
  camera.name = "calib-air";
  const std::string yaml = a.format == "opencv" ? CameraToOpenCvYaml(camera) : CameraToRosYaml(camera);
  if (!a.report_dir.empty() && !WriteCalibrationReport(a.report_dir, report, !a.no_plots, &error))
    throw InputError(error);
  if (!a.json_path.empty() && !WriteFileAtomically(a.json_path, CalibrationReportJson(report), &error))
    throw InputError(error);
  WriteOutput(a.output_path, yaml, context);
  if (a.output_path == "-" || a.output_path.empty()) return;
  std::ostringstream line;
  line << "calib-air: " << r.used_views.size() << " of " << d.all.size() << " views";
  if (d.cached > 0) line << " (" << d.cached << " detections from the cache)";
  line << ", RMS " << r.rms_px << " px";
  if (r.opencv_rms_px >= 0.0) line << " (OpenCV " << r.opencv_rms_px << " px)";
  line << "; fx " << camera.fx_px << ", fy " << camera.fy_px << ", cx " << camera.cx_px << ", cy " << camera.cy_px;
  if (!r.rejected_corners.empty() || !r.rejected_views.empty())
    line << "; dropped " << r.rejected_corners.size() << " corners, " << r.rejected_views.size() << " views";
  *context->out << line.str() << "; wrote " << a.output_path << "\n";
  if (report.cross_validation)
    *context->out << "calib-air: " << report.cross_validation->folds << "-fold cross-validation: train RMS "
                  << report.cross_validation->train_rms_px_all << " px, held-out RMS "
                  << report.cross_validation->test_rms_px_all << " px\n";
}

}  // namespace

void AddCalibCommand(CLI::App& app, CommandContext* context) {
  auto args = std::make_shared<CalibArgs>();
  CLI::App* cmd = app.add_subcommand(
      "calib-air",
      "In-air intrinsic calibration from images of a chessboard, circle grid or ChArUco board (OpenCV start, "
      "Ceres refinement, report)");
  cmd->add_option("--target", args->target_path,
                  "Target YAML (type: chessboard | circles | asymmetric_circles | charuco, see docs/calibration.md)")
      ->required();
  cmd->add_option("--images", args->images, "Folder or glob of images");
  cmd->add_option("--video", args->video, "A video file; with --frame-stride");
  cmd->add_option("--frame-stride", args->frame_stride, "With --video: use every Nth frame");
  cmd->add_option("-o,--output", args->output_path, "Camera file to write ('-' for stdout)")->required();
  cmd->add_option("--format", args->format, "ros (camera_info) or opencv (FileStorage)")
      ->check(CLI::IsMember({"ros", "opencv"}));
  cmd->add_option("--report", args->report_dir,
                  "Report folder: report.md, report.json, PNG plots (residuals, per-view RMS, coverage, "
                  "projection uncertainty)");
  cmd->add_option("--json", args->json_path, "The report's JSON alone, to a file");
  cmd->add_option("--cache", args->cache_path,
                  "Detection cache (JSON): a re-run with other solver options does not detect again");
  cmd->add_option("--model", args->model, "radtan (pinhole, k1 k2 p1 p2 k3) or fisheye (equidistant, k1..k4)")
      ->check(CLI::IsMember({"radtan", "fisheye"}));
  cmd->add_flag("--fix-k3", args->fix_k3, "Keep k3 at 0");
  cmd->add_flag("--zero-tangent", args->zero_tangent, "Keep p1 = p2 = 0");
  cmd->add_flag("--fix-aspect-ratio", args->fix_aspect_ratio, "fy = fx");
  cmd->add_flag("--fix-principal-point", args->fix_principal_point, "cx, cy at the image centre");
  cmd->add_option("--huber", args->huber_px, "Huber loss with this scale (px) on every corner; 0: plain least squares");
  cmd->add_option("--outlier-sigma", args->outlier_sigma,
                  "Drop corners beyond this many sigma of the robust corner error, then views above "
                  "--view-outlier-ratio x the median view RMS, and solve again (0: off; e.g. 5)");
  cmd->add_option("--view-outlier-ratio", args->view_outlier_ratio, "See --outlier-sigma (default 3)");
  cmd->add_flag("--sb", args->sector_based, "findChessboardCornersSB instead of the classic detector");
  cmd->add_option("--subpix-window", args->subpix_window, "cornerSubPix half window (11: a 23 x 23 window)");
  cmd->add_option("--subpix-iterations", args->subpix_iterations, "cornerSubPix iterations");
  cmd->add_option("--subpix-eps", args->subpix_epsilon, "cornerSubPix termination epsilon");
  cmd->add_option("--charuco-min-corners", args->charuco_min_corners, "ChArUco: fewer corners and the view is unused");
  cmd->add_option("--folds", args->folds, "k-fold cross-validation over views (k >= 2; 0: off)");
  cmd->add_option("--uncertainty-step", args->uncertainty_step_px, "Grid of the projection-uncertainty map (px)")
      ->check(CLI::Range(1.0, 1000.0));
  cmd->add_option("--uncertainty-distance", args->uncertainty_distance_m,
                  "Range (m) of the points the uncertainty map projects; 0: at infinity")
      ->check(CLI::Range(0.0, 1e6));
  cmd->add_flag("--no-plots", args->no_plots, "Report without PNG plots");
  cmd->add_flag("--quiet", args->quiet, "No progress display");
  cmd->callback([args, context]() { RunCalibAir(*args, context); });

  auto compare = std::make_shared<std::array<std::string, 2>>();
  auto step = std::make_shared<double>(20.0);
  CLI::App* cmp = app.add_subcommand(
      "calib-compare", "Difference in projection (px) between two calibrations over the image");
  cmp->add_option("first", (*compare)[0], "Camera file A")->required();
  cmp->add_option("second", (*compare)[1], "Camera file B")->required();
  cmp->add_option("--step", *step, "Grid spacing (px)")->check(CLI::PositiveNumber);
  cmp->callback([compare, step, context]() {
    std::string error;
    const auto a = ReadCameraFile((*compare)[0], &error);
    if (!a) throw InputError(error);
    const auto b = ReadCameraFile((*compare)[1], &error);
    if (!b) throw InputError(error);
    const ProjectionDifference d = CompareProjections(*a, *b, *step);
    if (d.compared == 0) throw InputError((*compare)[0] + " vs " + (*compare)[1] + ": " + d.message);
    nlohmann::json j = {{"first", (*compare)[0]},     {"second", (*compare)[1]},   {"grid_points", d.grid_points},
                        {"compared", d.compared},     {"mean_px", d.mean_px},      {"rms_px", d.rms_px},
                        {"max_px", d.max_px},         {"max_at_px", {d.max_at_u_px, d.max_at_v_px}}};
    *context->out << j.dump() << "\n";
  });
}

}  // namespace dockbench

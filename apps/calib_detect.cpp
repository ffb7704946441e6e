#include "calib_detect.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <ostream>

#include "dockbench/calib/detection_cache.h"  // FileStamp
#include "dockbench/calib/water_calibration.h"
#include "frame_source.h"

namespace dockbench {

calib::ViewSet DetectViews(const DetectionSource& a,
                           const calib::CalibrationTarget& target,
                           const calib::DetectionOptions& detection,
                           CommandContext* context) {
  const bool progress = !a.quiet && ::isatty(STDERR_FILENO);
  calib::ViewSetOptions options;
  options.detection = detection;
  options.cache_path = a.cache_path;
  // Not a terminal (a log, a script): a line every few seconds instead of
  // a counter in place, so that a long detection is seen to go on.
  auto last_line = std::chrono::steady_clock::now();
  if (progress)
    options.progress = [&](int index, int total, const std::string& name) {
      if (a.video.empty())
        *context->err << "\r" << a.command << ": detecting " << index + 1 << "/" << total
                      << std::flush;
      else
        *context->err << "\r" << a.command << ": " << name << std::flush;
    };
  else if (!a.quiet)
    options.progress = [&](int index, int total, const std::string& name) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_line < std::chrono::seconds(5)) return;
      last_line = now;
      *context->err << a.command << ": detecting " << index + 1
                    << (total > 0 ? "/" + std::to_string(total) : std::string()) << " ("
                    << name << ")\n";
    };
  calib::ViewSet views;
  if (!a.video.empty()) {
    FrameSource frames("", "", a.video, a.frame_stride);
    views = calib::DetectViewsInFrames(
        [&](std::string* name, cv::Mat* image, std::string* error) {
          return frames.Next(name, image, error);
        },
        frames.total(), a.video, calib::FileStamp(a.video), target, options);
  } else {
    views = calib::DetectViewsInImages(a.images, target, options);
  }
  if (progress && !views.all.empty()) *context->err << "\n";
  if (!views.cache_note.empty() && !a.quiet)
    *context->err << a.command << ": " << views.cache_note << "\n";
  if (views.status == calib::ViewSetStatus::kCacheUnreadable)
    throw InputError("--cache " + views.message);
  if (!views.ok()) throw InputError(views.message);
  return views;
}

void DeclareCalibOutputs(const CalibFlags& a, CommandOutputs* outputs) {
  outputs->Input(a.target_path).Images(a.images).Input(a.video);
  outputs->Folder(a.report_dir, "--report")
      .File(a.json_path, "--json")
      .File(a.cache_path, "--cache");
}

void AddCalibFlags(CLI::App* cmd, CalibFlags* a, bool target_required) {
  auto* target =
      cmd->add_option("--target", a->target_path,
                      "Target YAML (type: chessboard | circles | asymmetric_circles | "
                      "charuco, see docs/calibration.md)");
  if (target_required) target->required();
  cmd->add_option("--images", a->images, "Folder or glob of images");
  cmd->add_option("--video", a->video, "A video file; with --frame-stride");
  cmd->add_option("--frame-stride", a->frame_stride, "With --video: use every Nth frame");
  cmd->add_option("--report", a->report_dir, "Report folder (Markdown, JSON, PNG plots)");
  cmd->add_option("--json", a->json_path, "The report's JSON alone, to a file");
  cmd->add_option(
      "--cache", a->cache_path,
      "Detection cache (JSON): a re-run with other solver options does not detect again");
  cmd->add_flag("--fix-k3", a->fix_k3, "Keep k3 at 0");
  cmd->add_flag("--zero-tangent", a->zero_tangent, "Keep p1 = p2 = 0");
  cmd->add_flag("--fix-aspect-ratio", a->fix_aspect_ratio, "fy = fx");
  cmd->add_flag("--fix-principal-point", a->fix_principal_point,
                "cx, cy at the image centre");
  cmd->add_option(
      "--huber", a->huber_px,
      "Huber loss with this scale (px) on every corner; 0: plain least squares");
  cmd->add_option(
      "--outlier-sigma", a->outlier_sigma,
      "Drop corners beyond this many sigma of the robust corner error, then views above "
      "--view-outlier-ratio x the median view RMS, and solve again (0: off; e.g. 5)");
  cmd->add_option("--view-outlier-ratio", a->view_outlier_ratio,
                  "See --outlier-sigma (default 3)");
  cmd->add_flag("--sb", a->sector_based,
                "findChessboardCornersSB instead of the classic detector");
  cmd->add_option("--subpix-window", a->subpix_window,
                  "cornerSubPix half window (11: a 23 x 23 window)");
  cmd->add_option("--subpix-iterations", a->subpix_iterations, "cornerSubPix iterations");
  cmd->add_option("--subpix-eps", a->subpix_epsilon, "cornerSubPix termination epsilon");
  cmd->add_option("--charuco-min-corners", a->charuco_min_corners,
                  "ChArUco: fewer corners and the view is unused");
  cmd->add_option("--folds", a->folds,
                  "k-fold cross-validation over views (k >= 2; 0: off)");
  cmd->add_option("--uncertainty-step", a->uncertainty_step_px,
                  "Grid of the projection-uncertainty map (px)")
      ->check(CLI::Range(1.0, 1000.0));
  cmd->add_option("--uncertainty-distance", a->uncertainty_distance_m,
                  "Range (m) of the points the uncertainty map projects; 0: at infinity")
      ->check(CLI::Range(0.0, 1e6));
  cmd->add_flag("--no-plots", a->no_plots, "Report without PNG plots");
  cmd->add_flag("--quiet", a->quiet, "No progress display");
}

calib::DetectionOptions DetectionOptionsOf(const CalibFlags& a) {
  calib::DetectionOptions detection;
  detection.use_sector_based = a.sector_based;
  detection.subpix_half_window = a.subpix_window;
  detection.subpix_max_iterations = a.subpix_iterations;
  detection.subpix_epsilon = a.subpix_epsilon;
  detection.charuco_min_corners = a.charuco_min_corners;
  std::string error;
  if (!detection.Validate(&error)) throw InputError("detection options: " + error);
  return detection;
}

calib::CalibrationOptions CalibrationOptionsOf(const CalibFlags& a) {
  calib::CalibrationOptions options;
  options.model =
      a.model == "fisheye" ? DistortionModel::kFisheye : DistortionModel::kRadTan;
  options.fix_k3 = a.fix_k3;
  options.zero_tangent = a.zero_tangent;
  options.fix_aspect_ratio = a.fix_aspect_ratio;
  options.fix_principal_point = a.fix_principal_point;
  options.huber_px = a.huber_px;
  options.outlier_sigma = a.outlier_sigma;
  options.view_outlier_ratio = a.view_outlier_ratio;
  if (options.model == DistortionModel::kFisheye && (a.fix_k3 || a.zero_tangent))
    throw InputError("--fix-k3 / --zero-tangent: the fisheye model has neither");
  std::string error;
  if (!options.Validate(&error)) throw InputError("solver options: " + error);
  return options;
}

DetectionSource DetectionSourceOf(const CalibFlags& a, const std::string& command) {
  if (a.images.empty() == a.video.empty())
    throw InputError("give exactly one of --images and --video");
  if (a.frame_stride < 1) throw InputError("--frame-stride: must be at least 1");
  if (a.frame_stride != 1 && a.video.empty())
    throw InputError("--frame-stride: applies to --video (every Nth frame of it)");
  return {a.images, a.video, a.frame_stride, a.cache_path, a.quiet, command};
}

calib::PinholeReportOptions PinholeReportOptionsOf(const CalibFlags& a) {
  calib::PinholeReportOptions o;
  o.target_path = a.target_path;
  o.images_source = a.video.empty() ? a.images : a.video;
  o.folds = a.folds;
  o.uncertainty_distance_mm = 1000.0 * a.uncertainty_distance_m;
  o.uncertainty_step_px = a.uncertainty_step_px;
  return o;
}

calib::CalibrationReportInput PinholeReportInput(const CalibFlags& a,
                                                 const calib::CalibrationTarget& target,
                                                 const calib::DetectionOptions& detection,
                                                 const calib::CalibrationOptions& options,
                                                 const calib::ViewSet& d,
                                                 const calib::CalibrationResult& r) {
  calib::CalibrationReportInput in;
  std::string error;
  if (!calib::MakePinholeReportInput(d, target, detection, options, r,
                                     PinholeReportOptionsOf(a), &in, &error))
    throw InputError("--folds: " + error);
  return in;
}

}  // namespace dockbench

#include "calib_detect.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <ostream>

#include "dockbench/calib/detection_cache.h"  // FileStamp
#include "dockbench/calib/water_calibration.h"
#include "frame_source.h"
#include "option_flags.h"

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
  if (!views.ok()) RaiseOutcome(calib::OutcomeOf(views.status), views.message);
  return views;
}

void DeclareCalibOutputs(const CalibFlags& a, CommandOutputs* outputs) {
  outputs->Input(a.target_path).Images(a.images).Input(a.video);
  outputs->Folder(a.report_dir, "--report")
      .File(a.json_path, "--json")
      .File(a.cache_path, "--cache");
}

void AddCalibFlags(CLI::App* cmd, std::shared_ptr<CalibFlags> a, bool target_required,
                   bool own_model) {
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
  // Detection, solver and report: the table Python's keywords come from too.
  AddOptionFlags(cmd, workflow::CalibOptionTable(),
                 std::shared_ptr<workflow::CalibOptions>(a, &a->options),
                 own_model ? AllFlagsBut({"--model"}) : nullptr);
  cmd->add_flag("--no-plots", a->no_plots, "Report without PNG plots");
  cmd->add_flag("--quiet", a->quiet, "No progress display");
}

void CheckCalibOptions(const CalibFlags& a) {
  std::string error;
  if (!a.options.Validate(workflow::kTargetDetection | workflow::kCalibrationSolve, false,
                          &error))
    throw InputError(error);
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
  calib::PinholeReportOptions o = workflow::PinholeReportOptionsOf(a.options);
  o.target_path = a.target_path;
  o.images_source = a.video.empty() ? a.images : a.video;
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

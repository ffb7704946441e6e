// `dockbench pose`: the flags of its request (workflow/pose_request.h), the
// frame source, and the staging of what the job returns.
#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/core/utility.hpp>
#include <thread>

#include "commands.h"
#include "dockbench/io/camera_io.h"
#include "dockbench/io/frame_reader.h"
#include "dockbench/io/json_text.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/io/observations_io.h"
#include "dockbench/io/pose_writer.h"
#include "dockbench/lights/sequence_report.h"
#include "dockbench/pose/layout.h"
#include "dockbench/workflow/pixel_run.h"
#include "dockbench/workflow/pose_filter.h"
#include "dockbench/workflow/pose_frames.h"
#include "dockbench/workflow/pose_request.h"
#include "dockbench/workflow/pose_run.h"
#include "frame_source.h"
#include "option_flags.h"
#include "outputs.h"

namespace dockbench {
namespace {

// A frame named by a file or a pixels row may not be UTF-8 (io/json_text.h):
// its invalid bytes become U+FFFD in the JSON output, said once a run.
void NoteReplacedFrameNames(std::ostream* err) {
  *err << "dockbench: note: a frame name is not UTF-8: the JSON output writes its "
          "invalid bytes as U+FFFD\n";
}

// The command line's own part of a run: the sources (one of them becomes
// the request's), the outputs and how they are printed. The job's options
// are the request's, set through its table (option_flags.h).
struct PoseArgs {
  workflow::PoseRequest request;
  std::string pixels_path, image_path, images_path, video_path;
  std::string output_path = "-", format, annotate_dir, report_dir, smooth_path,
              times_path;
  bool no_plots = false, quiet = false, all_candidates = false;
  std::function<bool(const char*)> given = [](const char*) { return false; };
};

// Output options that would be accepted and then have no effect in this run
// are refused by name, as the job's own are (PoseOptions::Validate).
void RefuseOutputOptionsThatWouldNotAct(const PoseArgs& a, const std::string& format) {
  const bool pixels = !a.pixels_path.empty();
  std::string refused;
  for (const char* name : {"--annotate", "--report", "--no-plots"})
    if (pixels && a.given(name))
      refused += (refused.empty() ? "" : ", ") + std::string(name);
  if (a.given("--frame-stride") && pixels)
    refused += (refused.empty() ? "" : ", ") + std::string("--frame-stride");
  if (!refused.empty())
    throw InputError(
        refused +
        ": apply to camera frames (--image, --images, --video), not to --pixels");
  if (!a.smooth_path.empty() && !a.request.options.filter)
    throw InputError("--smooth: applies with --filter (it smooths the filter's track)");
  if (!a.times_path.empty() && !a.request.options.filter)
    throw InputError("--times: applies with --filter (the filter's times)");
  if (!a.times_path.empty() && (pixels || !a.video_path.empty()))
    throw InputError(
        "--times: applies to --images and --image (a pixels file gives its time_s "
        "column, a video its own times)");
  if (format == "csv" && a.all_candidates)
    throw InputError(
        "--all-candidates: lists the candidates in JSON output; a CSV row "
        "holds the best pose");
  if (pixels) return;
  if (a.given("--frame-stride") && a.video_path.empty())
    throw InputError("--frame-stride: applies to --video (every Nth frame of it)");
  if (a.no_plots && a.report_dir.empty())
    throw InputError("--no-plots: applies to --report");
}

// --smooth FILE: the filter's history kept from the first frame, and the
// smoothed track staged once the run is done (CSV by the file's extension).
void KeepHistoryForSmoothing(const PoseArgs& a, workflow::PoseFilter* filter) {
  std::string error;
  if (!a.smooth_path.empty() && !filter->KeepHistory(&error))
    throw RunError("--smooth: " + error);
}

void StageSmoothed(const PoseArgs& a, const workflow::PoseFilter& filter,
                   CommandOutputs* outputs) {
  if (a.smooth_path.empty()) return;
  const auto dot = a.smooth_path.find_last_of('.');
  const bool csv = dot != std::string::npos && a.smooth_path.substr(dot) == ".csv";
  std::ofstream out = outputs->StagingStream(a.smooth_path);
  std::string error;
  if (!filter.WriteSmoothed(out, csv, &error)) throw RunError("--smooth: " + error);
  CommandOutputs::CloseStream(&out, a.smooth_path);
}

void RunPoseOnImages(const PoseArgs& a, const CameraModel& camera, const Layout& layout,
                     const std::string& format, CommandOutputs* outputs,
                     CommandContext* context) {
  std::string error;
  FrameSource source(a.image_path, a.images_path, a.video_path, a.request.frame_stride);
  if (!a.times_path.empty()) source.UseTimesFile(a.times_path);
  // The frames' own times (a video's presentation times, a times file's)
  // unless --fps says the rate; a video's stated rate where it gives none.
  const bool own_times = source.has_times() && !(a.request.options.fps > 0.0);
  auto poser =
      workflow::FramePoser::Create(camera, layout, a.request.options, &error,
                                   a.request.frame_stride, source.fps(), own_times);
  if (!poser) throw InputError(error);
  if (poser->filter()) KeepHistoryForSmoothing(a, poser->filter());
  workflow::CameraFramesRunSettings settings;
  settings.format = format == "csv" ? workflow::PoseOutputFormat::kCsv
                                    : workflow::PoseOutputFormat::kJson;
  settings.all_candidates = a.all_candidates;
  settings.annotate = !a.annotate_dir.empty();
  settings.keep_sequence = !a.report_dir.empty();
  settings.single_image = !a.image_path.empty();
  settings.frames_are_files = a.video_path.empty();
  settings.camera_path = a.request.camera_path;
  if (own_times)
    settings.frame_time = [&source](const std::string& name) {
      return source.TimeOf(name);
    };
  std::string annotate_staging;  // made at the first annotated frame
  const workflow::AnnotatedFrameSink annotated =
      [&](const std::string& name, const std::vector<unsigned char>& png,
          std::string* why) {
        if (annotate_staging.empty())
          annotate_staging = outputs->StagingFolder(a.annotate_dir);
        std::ofstream file(std::filesystem::path(annotate_staging) / name,
                           std::ios::binary);
        file.write(reinterpret_cast<const char*>(png.data()),
                   static_cast<std::streamsize>(png.size()));
        if (file.flush()) return true;
        *why = a.annotate_dir + ": cannot write " + name + " (disk full?)";
        return false;
      };
  const bool show_progress = !a.quiet && ::isatty(STDERR_FILENO);
  const workflow::FrameProgress progress = [&](int frames) {
    *context->err << "\rframe " << frames
                  << (source.total() > 0 ? "/" + std::to_string(source.total()) : "")
                  << std::flush;
  };
  // Written as the run goes: a long clip costs time, not memory.
  std::ofstream output = outputs->StagingStream(a.output_path);
  // The next frames decoded while this one is posed (the reader is
  // destroyed before the source it reads): a file's on each core (a 1280 x
  // 960 PNG decodes in 15 ms, six times its pose), a video's in order on one
  // thread. Those threads have the other cores: OpenCV's own workers,
  // spinning for the short per-frame calls, only took turns with them (a
  // 30-frame pool clip 4 % faster without them; docs/benchmarks.md). The
  // decoded frames come from the main heap, whose freed buffers the next
  // frame reuses (apps/main.cpp): heaps of their own were trimmed and faulted
  // in again (1,700 of a 30-frame clip's 2,800 page faults).
  cv::setNumThreads(0);
  mallopt(M_ARENA_MAX, 1);
  const int workers =
      source.is_video() ? 1 : std::clamp<int>(std::thread::hardware_concurrency(), 1, 8);
  const io::FrameReader frames = io::DecodeAhead(
      [&](io::PendingFrame* frame) { return source.NextPending(frame); }, workers, 2);
  // The sequence report's frames in a temporary file: any clip length.
  lights::SequenceLog sequence;
  if (settings.keep_sequence && !sequence.Open(&error))
    throw RunError("--report: " + error);
  const workflow::CameraFramesRun run = workflow::PoseCameraFrames(
      *poser, frames, settings, annotated,
      show_progress ? progress : workflow::FrameProgress{},
      [&output](const std::string& text) { output << text; }, &sequence);
  if (show_progress) *context->err << "\n";
  if (run.replaced_invalid_utf8) NoteReplacedFrameNames(context->err);
  switch (run.status) {
    case workflow::CameraFramesRunStatus::kOk:
      break;
    case workflow::CameraFramesRunStatus::kWrongCamera:
    case workflow::CameraFramesRunStatus::kStopped:
      throw InputError(run.message);
    case workflow::CameraFramesRunStatus::kNoFrames:
      throw InputError((a.video_path.empty() ? a.images_path : a.video_path) +
                       ": no frame could be read (not a video OpenCV can decode?)");
  }
  CommandOutputs::CloseStream(&output, a.output_path);
  if (!a.report_dir.empty()) {
    const std::string title =
        "Pose track: " + (a.video_path.empty() ? a.images_path : a.video_path);
    const lights::SequenceSource frames_logged =
        [&sequence](const std::function<void(const lights::SequenceFrame&)>& visit,
                    std::string* why) { return sequence.ForEach(visit, why); };
    if (!lights::FillSequenceReport(outputs->StagingFolder(a.report_dir), title,
                                    frames_logged, !a.no_plots, &error))
      throw RunError("--report: " + error);
  }
  if (poser->filter()) StageSmoothed(a, *poser->filter(), outputs);
  outputs->Commit();
  // What the run found, in one line, terminal or not (a log, a script).
  if (!a.quiet) *context->err << run.Summary() << "\n";
}

void RunPose(PoseArgs& a, CommandContext* context) {
  CommandOutputs outputs("pose", context);
  for (const auto* input :
       {&a.request.camera_path, &a.request.layout_path, &a.pixels_path, &a.image_path,
        &a.video_path, &a.request.options.survey_path, &a.times_path})
    outputs.Input(*input);
  outputs.Images(a.images_path);
  outputs.File(a.output_path, "-o")
      .Folder(a.annotate_dir, "--annotate")
      .Folder(a.report_dir, "--report")
      .File(a.smooth_path, "--smooth")
      .Check();
  std::string error;
  const auto camera = io::ReadCameraFile(a.request.camera_path, &error);
  if (!camera) throw InputError(error);
  const auto layout = io::ReadLayoutFile(a.request.layout_path, &error);
  if (!layout) throw InputError(error);
  NoteLayoutUnits(*layout, a.request.layout_path, context);
  const int sources = !a.pixels_path.empty() + !a.image_path.empty() +
                      !a.images_path.empty() + !a.video_path.empty();
  if (sources != 1)
    throw InputError("give exactly one of --pixels, --image, --images, --video");
  workflow::PoseRequest& request = a.request;
  using workflow::PoseSource;
  request.source = !a.pixels_path.empty()   ? PoseSource::kPixels
                   : !a.image_path.empty()  ? PoseSource::kImage
                   : !a.images_path.empty() ? PoseSource::kImages
                                            : PoseSource::kVideo;
  request.source_path = a.pixels_path + a.image_path + a.images_path + a.video_path;
  std::string format = a.format;
  if (format.empty()) {
    const auto dot = a.output_path.find_last_of('.');
    format = (dot != std::string::npos && a.output_path.substr(dot) == ".csv") ? "csv"
                                                                               : "json";
  }
  RefuseOutputOptionsThatWouldNotAct(a, format);
  if (!request.Validate(&error)) throw InputError(error);
  if (request.source != PoseSource::kPixels) {
    RunPoseOnImages(a, *camera, *layout, format, &outputs, context);
    return;
  }
  auto poser =
      workflow::PixelPoser::Create(*camera, *layout, request.options, a.pixels_path,
                                   a.request.layout_path, false, &error);
  if (!poser) throw InputError(error);
  if (poser->filter()) KeepHistoryForSmoothing(a, poser->filter());
  // Frame by frame, read, posed and written: a log of millions of frames
  // costs time, not memory (docs/benchmarks.md, "Memory").
  const auto stream = io::ObservationStream::Open(a.pixels_path, &error);
  if (!stream) throw InputError(error);
  std::ofstream out = outputs.StagingStream(a.output_path);
  workflow::PixelStreamSettings settings;
  settings.format = format == "csv" ? workflow::PoseOutputFormat::kCsv
                                    : workflow::PoseOutputFormat::kJson;
  settings.all_candidates = a.all_candidates;
  const auto run = workflow::PosePixelStream(
      *poser, [&](io::FrameObservation* f, std::string* e) { return stream->Next(f, e); },
      settings, [&](const std::string& text) { out << text; }, &error);
  if (!run) throw InputError(error);
  if (run->replaced_invalid_utf8) NoteReplacedFrameNames(context->err);
  CommandOutputs::CloseStream(&out, a.output_path);
  if (poser->filter()) StageSmoothed(a, *poser->filter(), &outputs);
  outputs.Commit();
}

}  // namespace

void AddPoseCommand(CLI::App& app, CommandContext* context) {
  auto args = std::make_shared<PoseArgs>();
  CLI::App* cmd = app.add_subcommand(
      "pose", "Estimate the station pose from landmark pixels (RPnP + Ceres refinement)");
  AddOverwriteFlag(cmd, context);
  // Two runs that work, from the repository's root: the options that make
  // the real pool footage pose were only in docs/lights.md.
  cmd->footer(
      "Examples (from the repository's root):\n"
      "  dockbench pose --camera fixtures/cameras/synthetic_1280x960.yaml --layout "
      "fixtures/layouts/paper_ring8.yaml --pixels fixtures/pose/approach_pixels.csv "
      "--pixel-sigma 0.5\n"
      "  dockbench pose --camera fixtures/cameras/donn_pool_720x576.yaml --layout "
      "fixtures/layouts/donn_pool_station_drawing.yaml --images "
      "'../shared/data/donn-pool/frames/frame_62*.jpg' --colour-key layout "
      "--attitude-prior 0,0,20 --layout-sigma 40 --track --report pool-report\n"
      "(the pool footage: LEDs found by colour, the station roughly upright, the drawing "
      "a few centimetres off, identities carried from frame to frame; docs/lights.md)");
  cmd->add_option("--camera", args->request.camera_path,
                  "Camera intrinsics (ROS or OpenCV YAML)")
      ->required();
  cmd->add_option("--layout", args->request.layout_path, "Landmark layout YAML")
      ->required();
  cmd->add_option("--pixels", args->pixels_path,
                  "Landmark pixels: CSV (frame,id,u,v) or JSON lines");
  cmd->add_option("--image", args->image_path,
                  "One image: detect the lights, match, pose");
  cmd->add_option("--images", args->images_path,
                  "A folder or glob of images, in name order");
  cmd->add_option("--video", args->video_path, "A video file (OpenCV VideoCapture)");
  cmd->add_option("--frame-stride", args->request.frame_stride,
                  "With --video: use every Nth frame");
  cmd->add_option(
      "--annotate", args->annotate_dir,
      "Write each frame with blobs, assignment, reprojection and axes drawn to DIR");
  cmd->add_option("--report", args->report_dir,
                  "Write a sequence report to DIR: statuses, lights used, residuals, "
                  "time, the pose track "
                  "(track.csv, track.png) and its frame-to-frame jumps");
  cmd->add_flag("--no-plots", args->no_plots, "With --report: do not run gnuplot");
  cmd->add_option("--times", args->times_path,
                  "With --filter on --images: a CSV of each frame's time (columns frame, "
                  "the file name, and time_s); a video gives its own");
  cmd->add_option("--smooth", args->smooth_path,
                  "With --filter: write the offline smoother's track (every frame's pose "
                  "and sigma from all frames of its track) to FILE (.csv: CSV, else JSON "
                  "lines)");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress display");
  cmd->add_option("-o,--output", args->output_path, "Output file ('-' for stdout)");
  cmd->add_option("--format", args->format, "json (one object per line) or csv")
      ->check(CLI::IsMember({"json", "csv"}));
  cmd->add_flag("--all-candidates", args->all_candidates, "List every refined candidate");
  // The job's options, from the table Python's keywords come from too.
  AddOptionFlags(cmd, workflow::PoseOptionTable(),
                 std::shared_ptr<workflow::PoseOptions>(args, &args->request.options));
  args->given = [cmd](const char* name) { return cmd->count(name) > 0; };
  cmd->callback([args, context]() { RunPose(*args, context); });
}

}  // namespace dockbench

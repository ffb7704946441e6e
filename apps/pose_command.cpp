// `dockbench pose`: poses from landmark pixels, frame by frame.
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "commands.h"
#include "dockbench/io/camera_io.h"
#include "dockbench/io/file_util.h"
#include "dockbench/io/json_text.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/io/observations_io.h"
#include "dockbench/io/pose_writer.h"
#include "dockbench/workflow/pose_frames.h"
#include "dockbench/lights/sequence_report.h"
#include "dockbench/navigation/survey.h"
#include "dockbench/peer/opencv_pnp.h"
#include "dockbench/workflow/pose_pixels.h"
#include "dockbench/pose/estimate.h"
#include "dockbench/pose/layout.h"
#include "frame_source.h"
#include "outputs.h"

namespace dockbench {
namespace {

// One frame's JSON line. A frame named by a file or a pixels row may not be
// UTF-8 (io/json_text.h): its invalid bytes become U+FFFD, said once.
struct JsonLine {
  std::ostream* err;
  bool noted = false;
  std::string operator()(const nlohmann::json& j) {
    bool replaced = false;
    std::string text = io::JsonText(j, -1, &replaced);
    if (replaced && !noted) {
      noted = true;
      *err << "dockbench: note: a frame name is not UTF-8: the JSON output writes its "
              "invalid bytes as U+FFFD\n";
    }
    return text;
  }
};

struct PoseArgs {
  std::string camera_path, layout_path, pixels_path, output_path = "-", format;
  // Image mode.
  std::string image_path, images_path, video_path, annotate_dir, survey_path, report_dir;
  bool no_plots = false;
  bool track = false, quiet = false, no_second_look = false;
  int frame_stride = 1;
  std::vector<int> roi;  // x, y, w, h
  std::string channel = "auto", merge = "distance", colour_key = "off", field = "frame";
  int threshold_window_px = 0;
  double threshold_percent = 15.0;
  double centroid_sigma_px = 0.0;
  double layout_sigma_mm = 0.0;
  std::string solver = "dockbench";
  bool no_refine = false, no_flip = false, all_candidates = false,
       opencv_refine_lm = false;
  std::string loss = "none";
  double loss_scale_px = 2.0;
  double pixel_sigma_px = 0.0;
  double consistency_gate = 3.09;
  std::vector<int> axis_pair_ids;
  std::vector<double> attitude_prior;  // pitch, roll, sigma (deg)
  // Whether the user gave an option (CLI11's count), so that an option of
  // the other mode is refused rather than silently ignored.
  std::function<bool(const char*)> given = [](const char*) { return false; };
};

// Options that act in one mode only. The lights pipeline (image mode)
// solves with its own assignment gate, centroid sigmas and planar check, so
// the pixel-mode solver options do not reach it; --centroid-sigma is its
// --pixel-sigma.
constexpr const char* kPixelModeOnly[] = {
    "--solver", "--opencv-refine-lm", "--axis-pair",   "--no-refine",       "--no-flip",
    "--loss",   "--loss-scale",       "--pixel-sigma", "--consistency-gate"};
constexpr const char* kImageModeOnly[] = {"--annotate",
                                          "--survey",
                                          "--track",
                                          "--no-second-look",
                                          "--roi",
                                          "--frame-stride",
                                          "--channel",
                                          "--merge",
                                          "--threshold-window",
                                          "--threshold-percent",
                                          "--centroid-sigma",
                                          "--layout-sigma",
                                          "--colour-key",
                                          "--report",
                                          "--no-plots",
                                          "--field"};

void RefuseOptionsOfTheOtherMode(const PoseArgs& a) {
  const bool pixels = !a.pixels_path.empty();
  std::string refused;
  auto collect = [&](const auto& names) {
    for (const char* name : names)
      if (a.given(name)) refused += (refused.empty() ? "" : ", ") + std::string(name);
  };
  if (pixels)
    collect(kImageModeOnly);
  else
    collect(kPixelModeOnly);
  if (refused.empty()) return;
  if (pixels)
    throw InputError(
        refused +
        ": apply to camera frames (--image, --images, --video), not to --pixels");
  throw InputError(
      refused +
      ": apply to --pixels only; with camera frames the lights pipeline solves (its "
      "pixel sigma is --centroid-sigma)");
}

// Options that would be accepted and then have no effect in this run are
// refused by name, as the other mode's are.
void RefuseOptionsThatWouldNotAct(const PoseArgs& a, const std::string& format) {
  if (format == "csv" && a.all_candidates)
    throw InputError(
        "--all-candidates: lists the candidates in JSON output; a CSV row "
        "holds the best pose");
  if (!a.pixels_path.empty()) {
    const bool opencv = a.solver != "dockbench";
    std::string refused;
    if (opencv) {
      for (const char* name :
           {"--no-refine", "--no-flip", "--loss", "--loss-scale", "--pixel-sigma",
            "--consistency-gate", "--axis-pair", "--attitude-prior"})
        if (a.given(name)) refused += (refused.empty() ? "" : ", ") + std::string(name);
      if (!refused.empty())
        throw InputError(refused + ": apply to the dockbench solver, not to --solver " +
                         a.solver);
    } else if (a.opencv_refine_lm) {
      throw InputError("--opencv-refine-lm: applies to an OpenCV --solver");
    }
    if (a.given("--loss-scale") && a.loss == "none")
      throw InputError("--loss-scale: applies to a robust --loss (huber, cauchy)");
    return;
  }
  if (a.given("--frame-stride") && a.video_path.empty())
    throw InputError("--frame-stride: applies to --video (every Nth frame of it)");
  if (a.no_plots && a.report_dir.empty())
    throw InputError("--no-plots: applies to --report");
}

void RunPoseOnImages(const PoseArgs& a, const CameraModel& camera, const Layout& layout,
                     const PoseEstimatorOptions& pose_options, const std::string& format,
                     CommandOutputs* outputs, CommandContext* context) {
  workflow::FramePoseOptions o;
  o.channel = a.channel;
  o.threshold_window_px = a.threshold_window_px;
  o.threshold_percent = a.threshold_percent;
  o.merge = a.merge;
  o.colour_key = a.colour_key;
  o.roi = a.roi;
  o.centroid_sigma_px = a.centroid_sigma_px;
  o.layout_sigma_mm = a.layout_sigma_mm;
  o.attitude_prior = pose_options.refine_options.attitude_prior;
  o.track = a.track;
  o.second_look = !a.no_second_look;
  o.field = a.field;
  if (a.frame_stride < 1) throw InputError("--frame-stride: must be >= 1");
  std::string error;
  if (!a.survey_path.empty()) {
    o.survey = navigation::ReadStationSurveyFile(a.survey_path, &error);
    if (!o.survey) throw InputError(error);
  }
  auto poser = workflow::FramePoser::Create(camera, layout, o, &error);
  if (!poser) throw InputError(error);
  FrameSource source(a.image_path, a.images_path, a.video_path, a.frame_stride);
  std::string output = format == "csv" ? workflow::FramePoseCsvHeader() : "";
  const bool progress = !a.quiet && ::isatty(STDERR_FILENO);
  std::string annotate_staging;  // made at the first annotated frame
  int count = 0;
  std::string wrong_camera;  // the first frame is not the camera's size
  const io::FrameReader next = [&](std::string* id, cv::Mat* image, std::string* why) {
    if (!source.Next(id, image, why)) return false;
    ++count;
    // A camera file of other images is the user's mistake, said at once
    // rather than as invalid_image on every frame; a later frame of another
    // size is that frame's problem (invalid_image, the run goes on).
    if (count == 1 && why->empty() && !image->empty() &&
        (image->cols != camera.width_px || image->rows != camera.height_px)) {
      wrong_camera = *id + ": the image is " + std::to_string(image->cols) + " x " +
                     std::to_string(image->rows) + " px, the camera file " +
                     a.camera_path + " is for " + std::to_string(camera.width_px) +
                     " x " + std::to_string(camera.height_px) +
                     " px: give the camera of these images";
      return false;
    }
    if (progress)
      *context->err << "\rframe " << count
                    << (source.total() > 0 ? "/" + std::to_string(source.total()) : "")
                    << std::flush;
    return true;
  };
  JsonLine json_line{context->err};
  std::map<std::string, int> statuses;
  const auto start = std::chrono::steady_clock::now();
  const workflow::FramePoseSink write = [&](const workflow::FramePose& pose,
                                          const cv::Mat& image, std::string* why) {
    ++statuses[lights::FrameStatusName(pose.lights.status)];
    // One image that cannot be read is the run's error, not a frame's.
    if (!a.image_path.empty() &&
        pose.lights.status == lights::FrameStatus::kInvalidImage) {
      *why = pose.lights.message;
      return false;
    }
    output += (format == "csv" ? workflow::FramePoseCsvRow(pose)
                               : json_line(workflow::FramePoseJson(
                                     pose, layout, a.all_candidates, a.track))) +
              "\n";
    if (a.annotate_dir.empty() || image.empty()) return true;
    std::vector<unsigned char> png;
    cv::imencode(
        ".png",
        workflow::AnnotateFrame(image, poser->pipeline_camera(), layout, pose.lights), png);
    std::string name = a.video_path.empty()
                           ? std::filesystem::path(pose.frame).stem().string()
                           : pose.frame;
    for (char& c : name)
      if (c == '/' || c == ':') c = '_';
    if (annotate_staging.empty())
      annotate_staging = outputs->StagingFolder(a.annotate_dir);
    const std::string path =
        (std::filesystem::path(annotate_staging) / (name + ".png")).string();
    std::ofstream file(path, std::ios::binary);
    file.write(reinterpret_cast<const char*>(png.data()),
               static_cast<std::streamsize>(png.size()));
    if (!file.flush()) {
      *why = a.annotate_dir + ": cannot write " + name + ".png (disk full?)";
      return false;
    }
    return true;
  };
  const workflow::FramesResult run =
      workflow::PoseFrames(*poser, next, write, !a.report_dir.empty());
  if (progress) *context->err << "\n";
  if (!wrong_camera.empty()) throw InputError(wrong_camera);
  if (run.status == workflow::FramesStatus::kStopped) throw InputError(run.message);
  if (run.status == workflow::FramesStatus::kNoFrames)
    throw InputError((a.video_path.empty() ? a.images_path : a.video_path) +
                     ": no frame could be read (not a video OpenCV can decode?)");
  outputs->Stage(a.output_path, output);
  if (!a.report_dir.empty()) {
    const std::string title =
        "Pose track: " + (a.video_path.empty() ? a.images_path : a.video_path);
    if (!lights::FillSequenceReport(outputs->StagingFolder(a.report_dir), title,
                                    run.sequence, !a.no_plots, &error))
      throw RunError("--report: " + error);
  }
  outputs->Commit();
  // What the run found, in one line, terminal or not (a log, a script).
  if (a.quiet) return;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ostringstream line;
  line << "pose: " << run.frames << " frame(s) in " << std::fixed << std::setprecision(2)
       << seconds << " s:";
  for (const auto& [status, n] : statuses) line << " " << status << " " << n << ",";
  std::string text = line.str();
  text.pop_back();
  *context->err << text << "\n";
}

void RunPose(const PoseArgs& a, CommandContext* context) {
  CommandOutputs outputs("pose", context);
  for (const auto* input : {&a.camera_path, &a.layout_path, &a.pixels_path, &a.image_path,
                            &a.video_path, &a.survey_path})
    outputs.Input(*input);
  outputs.Images(a.images_path);
  outputs.File(a.output_path, "-o")
      .Folder(a.annotate_dir, "--annotate")
      .Folder(a.report_dir, "--report")
      .Check();
  std::string error;
  const auto camera = io::ReadCameraFile(a.camera_path, &error);
  if (!camera) throw InputError(error);
  const auto layout = io::ReadLayoutFile(a.layout_path, &error);
  if (!layout) throw InputError(error);
  NoteLayoutUnits(*layout, a.layout_path, context);
  const int sources = !a.pixels_path.empty() + !a.image_path.empty() +
                      !a.images_path.empty() + !a.video_path.empty();
  if (sources != 1)
    throw InputError("give exactly one of --pixels, --image, --images, --video");
  RefuseOptionsOfTheOtherMode(a);

  std::string format = a.format;
  if (format.empty()) {
    const auto dot = a.output_path.find_last_of('.');
    format = (dot != std::string::npos && a.output_path.substr(dot) == ".csv") ? "csv"
                                                                               : "json";
  }
  RefuseOptionsThatWouldNotAct(a, format);

  workflow::PixelPoseOptions pixel_options;
  PoseEstimatorOptions& options = pixel_options.estimator;
  options.refine = !a.no_refine;
  options.add_planar_flip_candidates = !a.no_flip;
  options.pixel_sigma_px = a.pixel_sigma_px;
  options.consistency_gate_sigmas = a.consistency_gate;
  const auto loss = ParseRobustLoss(a.loss);
  if (!loss)
    throw InputError("--loss: unknown loss '" + a.loss + "' (none, huber, cauchy)");
  options.refine_options.loss = *loss;
  options.refine_options.loss_scale_px = a.loss_scale_px;
  if (!a.attitude_prior.empty()) {
    if (a.attitude_prior.size() != 3)
      throw InputError("--attitude-prior: expected PITCH_DEG,ROLL_DEG,SIGMA_DEG");
    options.refine_options.attitude_prior =
        AttitudePrior{a.attitude_prior[0], a.attitude_prior[1], a.attitude_prior[2]};
    if (a.pixel_sigma_px > 0.0)
      options.refine_options.prior_pixel_sigma_px = a.pixel_sigma_px;
  }
  pixel_options.solver = a.solver;
  pixel_options.opencv_refine_lm = a.opencv_refine_lm;
  pixel_options.axis_pair_ids = a.axis_pair_ids;
  std::optional<peer::OpenCvPnpMethod> opencv_method;
  if (!workflow::CheckPixelPoseOptions(pixel_options, &opencv_method, &error))
    throw InputError(error);
  if (a.pixels_path.empty()) {
    RunPoseOnImages(a, *camera, *layout, options, format, &outputs, context);
    return;
  }
  const auto frames = io::ReadObservationsFile(a.pixels_path, &error);
  if (!frames) throw InputError(error);
  const auto records = workflow::PosePixelFrames(*camera, *layout, *frames, pixel_options,
                                             a.pixels_path, a.layout_path, &error);
  if (!records) throw InputError(error);
  std::string output = format == "csv" ? io::PoseCsvHeader() : "";
  JsonLine json_line{context->err};
  for (const auto& record : *records)
    output +=
        (format == "csv" ? io::PoseCsvRow(record)
                         : json_line(io::PoseRecordJson(record, a.all_candidates))) +
        "\n";
  outputs.Stage(a.output_path, output);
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
  cmd->add_option("--camera", args->camera_path, "Camera intrinsics (ROS or OpenCV YAML)")
      ->required();
  cmd->add_option("--layout", args->layout_path, "Landmark layout YAML")->required();
  cmd->add_option("--pixels", args->pixels_path,
                  "Landmark pixels: CSV (frame,id,u,v) or JSON lines");
  cmd->add_option("--image", args->image_path,
                  "One image: detect the lights, match, pose");
  cmd->add_option("--images", args->images_path,
                  "A folder or glob of images, in name order");
  cmd->add_option("--video", args->video_path, "A video file (OpenCV VideoCapture)");
  cmd->add_option("--frame-stride", args->frame_stride,
                  "With --video: use every Nth frame");
  cmd->add_option(
      "--annotate", args->annotate_dir,
      "Write each frame with blobs, assignment, reprojection and axes drawn to DIR");
  cmd->add_option("--report", args->report_dir,
                  "Write a sequence report to DIR: statuses, lights used, residuals, "
                  "time, the pose track "
                  "(track.csv, track.png) and its frame-to-frame jumps");
  cmd->add_flag("--no-plots", args->no_plots, "With --report: do not run gnuplot");
  cmd->add_option(
      "--survey", args->survey_path,
      "Station survey YAML (latitude, longitude, depth, heading): add the camera's "
      "navigation fix");
  cmd->add_flag("--track", args->track,
                "Seed each frame's correspondence with the previous frame's pose");
  cmd->add_flag(
      "--no-second-look", args->no_second_look,
      "With a colour key: do not look again, where a frame's pose puts a light the "
      "detection missed, for its white core (docs/lights.md, the second look)");
  cmd->add_option("--roi", args->roi,
                  "Region of interest X,Y,WIDTH,HEIGHT (e.g. a detector's box)")
      ->delimiter(',')
      ->expected(4);
  cmd->add_option("--channel", args->channel,
                  "auto, gray, blue, green, red, max, weights");
  cmd->add_option("--colour-key", args->colour_key,
                  "Find lights by colour instead of the adaptive threshold: saturated "
                  "light channel well above the "
                  "weakest other (for LEDs beside white structure); off, layout (the "
                  "layout's light colour), blue, "
                  "green, red")
      ->check(CLI::IsMember({"off", "layout", "blue", "green", "red"}));
  cmd->add_option("--field", args->field,
                  "Interlaced video: detect and pose on one field (even or odd rows) "
                  "with that field's camera "
                  "(fy and cy halved); pixels in the output are field pixels")
      ->check(CLI::IsMember({"frame", "even", "odd"}));
  cmd->add_option("--threshold-window", args->threshold_window_px,
                  "Bradley-Roth window (px); 0: image size / 8");
  cmd->add_option("--threshold-percent", args->threshold_percent,
                  "Bradley-Roth percentage");
  cmd->add_option("--merge", args->merge,
                  "Blob merging: distance, kmeans (the paper's), none");
  cmd->add_option("--centroid-sigma", args->centroid_sigma_px,
                  "Centroid sigma for the covariance (px); 0: each blob's own estimate");
  cmd->add_option("--layout-sigma", args->layout_sigma_mm,
                  "How well the layout is known (mm, 1-sigma per light): widens the "
                  "correspondence gate by its "
                  "pixel equivalent at each light's depth; 0: exact")
      ->check(CLI::Range(0.0, 1e4));
  cmd->add_flag("-q,--quiet", args->quiet, "No progress display");
  cmd->add_option("-o,--output", args->output_path, "Output file ('-' for stdout)");
  cmd->add_option("--format", args->format, "json (one object per line) or csv")
      ->check(CLI::IsMember({"json", "csv"}));
  cmd->add_option("--solver", args->solver,
                  "dockbench, opencv-iterative, opencv-epnp, opencv-sqpnp, opencv-ippe");
  cmd->add_flag("--opencv-refine-lm", args->opencv_refine_lm,
                "With an OpenCV solver: follow it with solvePnPRefineLM");
  cmd->add_flag("--no-refine", args->no_refine, "RPnP only, no least-squares refinement");
  cmd->add_flag("--no-flip", args->no_flip,
                "Do not add the mirrored planar-ambiguity candidates");
  cmd->add_option("--loss", args->loss, "Robust loss: none, huber, cauchy");
  cmd->add_option("--loss-scale", args->loss_scale_px, "Robust loss scale (px)");
  cmd->add_flag("--all-candidates", args->all_candidates, "List every refined candidate");
  cmd->add_option("--axis-pair", args->axis_pair_ids,
                  "Force RPnP's rotation-axis pair: two landmark ids")
      ->delimiter(',')
      ->expected(2);
  cmd->add_option(
      "--pixel-sigma", args->pixel_sigma_px,
      "Pixel noise sigma for the covariance (px); 0 estimates it from residuals");
  cmd->add_option("--consistency-gate", args->consistency_gate,
                  "A fit whose chi-square (residuals over --pixel-sigma, or 2 px when "
                  "none is given) exceeds "
                  "the chi-square quantile at this many normal sigmas is "
                  "'inconsistent_fit', not 'ok' "
                  "(3.09: 0.1 % of consistent fits; 0: off)");
  cmd->add_option("--attitude-prior", args->attitude_prior,
                  "Prior on the station's pitch and roll: PITCH_DEG,ROLL_DEG,SIGMA_DEG")
      ->delimiter(',')
      ->expected(3);
  args->given = [cmd](const char* name) { return cmd->count(name) > 0; };
  cmd->callback([args, context]() { RunPose(*args, context); });
}

}  // namespace dockbench

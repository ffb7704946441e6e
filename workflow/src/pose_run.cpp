#include "dockbench/workflow/pose_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "dockbench/io/image_io.h"
#include "dockbench/io/json_text.h"
#include "dockbench/pose/symmetry.h"

namespace dockbench::workflow {

namespace {

// The annotated frame's file name: a file's stem, or a video's frame name,
// with no folder separators or drive-like colons.
std::string AnnotatedName(const std::string& frame, bool frames_are_files) {
  std::string name =
      frames_are_files ? std::filesystem::path(frame).stem().string() : frame;
  for (char& c : name)
    if (c == '/' || c == ':') c = '_';
  return name + ".png";
}

std::string WrongCamera(const std::string& frame, const cv::Mat& image,
                        const CameraModel& camera, const std::string& camera_path) {
  return frame + ": the image is " + std::to_string(image.cols) + " x " +
         std::to_string(image.rows) + " px, the camera file " + camera_path + " is for " +
         std::to_string(camera.width_px) + " x " + std::to_string(camera.height_px) +
         " px: give the camera of these images";
}

// The smallest rotation among the layout's symmetric relabelings (the
// attributes matching too), 360 when it has none.
double SmallestRelabelingDeg(const Layout& layout) {
  // The matcher's tolerance (lights/src/match.cpp): the relabelings it finds.
  const SymmetryReport symmetry = FindLayoutSymmetries(layout, 0.01);
  double smallest = 360.0;
  for (const auto& s : symmetry.symmetries)
    if (s.attributes_match) smallest = std::min(smallest, std::abs(s.angle_deg));
  return smallest;
}

// Options that cure what most frames show, from the options given and the
// statuses: a user's first run on footage with what --help shows gave 0 ok
// poses of 300, and the options that worked were only in docs/lights.md.
std::vector<std::string> Hints(const CameraFramesRun& run, const PoseOptions& o,
                               const Layout& layout, bool colour_frames) {
  // By the printed names the run counts under (FrameStatusName).
  auto count = [&](lights::FrameStatus status) {
    const auto it = run.frames_by_status.find(lights::FrameStatusName(status));
    return it == run.frames_by_status.end() ? 0 : it->second;
  };
  const int frames = std::max(run.frames, 1);
  const int unsolved = count(lights::FrameStatus::kNoConsistentAssignment) +
                       count(lights::FrameStatus::kUnseenLights);
  std::vector<std::string> hints;
  const std::string colour = lights::LayoutLightColour(layout);
  if (2 * unsolved > frames && o.colour_key == lights::ColourKeyChoice::kOff &&
      !colour.empty() && colour_frames)
    hints.push_back("the layout's lights are " + colour +
                    " and the frames are in colour: --colour-key layout finds the LEDs "
                    "by colour, not brightness (beside white structure; docs/lights.md)");
  if (2 * count(lights::FrameStatus::kNoConsistentAssignment) > frames &&
      !(o.layout_sigma_mm > 0.0))
    hints.push_back(
        "--layout-sigma MM when the layout is known to a few centimetres only (a "
        "drawing): it widens the correspondence gate by that error at each light's "
        "depth");
  const bool mostly_ambiguous = 2 * (count(lights::FrameStatus::kAmbiguous) +
                                     count(lights::FrameStatus::kUndecided) +
                                     count(lights::FrameStatus::kUnseenLights)) >
                                frames;
  if (!mostly_ambiguous) return hints;
  // A prior decides between relabelings that far apart when its sigma is at
  // most about a fifth of their angle: on the paper's ring (45 deg apart) 20
  // deg left all 150 rendered frames ambiguous and 10 solved them all; the
  // pool's station (90 deg) is solved with 20.
  const double relabeling_deg = SmallestRelabelingDeg(layout);
  const double sigma_deg = std::floor(relabeling_deg / 4.5 + 1e-9);
  const std::string example =
      "0,0," + std::to_string(static_cast<int>(std::clamp(sigma_deg, 1.0, 20.0)));
  if (!o.attitude_prior) {
    hints.push_back("--attitude-prior PITCH,ROLL,SIGMA (e.g. " + example +
                    ") when the station hangs upright: it decides among the layout's "
                    "symmetric relabelings (docs/layout.md)");
  } else if (o.attitude_prior->sigma_deg > sigma_deg && sigma_deg >= 1.0) {
    std::ostringstream given;
    given << o.attitude_prior->sigma_deg;
    hints.push_back("--attitude-prior ...," + given.str() +
                    ": a sigma that wide does not decide between this layout's "
                    "relabelings, " +
                    std::to_string(static_cast<int>(std::lround(relabeling_deg))) +
                    " deg apart; a sigma of at most " +
                    std::to_string(static_cast<int>(sigma_deg)) + " deg (e.g. " +
                    example + ") does");
  }
  return hints;
}

}  // namespace

CameraFramesRun PoseCameraFrames(FramePoser& poser, const io::FrameReader& next,
                                 const CameraFramesRunSettings& settings,
                                 const AnnotatedFrameSink& annotated,
                                 const FrameProgress& progress, const TextSink& text,
                                 lights::SequenceLog* sequence_log) {
  CameraFramesRun run;
  const CameraModel& camera = poser.camera();
  const Layout& layout = poser.layout();
  const bool csv = settings.format == PoseOutputFormat::kCsv;
  const TextSink emit = text ? text : [&run](const std::string& t) { run.output += t; };
  if (csv) emit(FramePoseCsvHeader(poser.options().filter));
  const auto start = std::chrono::steady_clock::now();
  int read = 0;
  // A camera file of other images is the user's mistake, said at once rather
  // than as invalid_image on every frame; a later frame of another size is
  // that frame's problem (invalid_image, the run goes on).
  const io::FrameReader checked = [&](std::string* id, cv::Mat* image, std::string* why) {
    if (!next(id, image, why)) return false;
    ++read;
    if (read == 1 && why->empty() && !image->empty() &&
        (image->cols != camera.width_px || image->rows != camera.height_px)) {
      run.status = CameraFramesRunStatus::kWrongCamera;
      run.message = WrongCamera(*id, *image, camera, settings.camera_path);
      return false;
    }
    if (progress) progress(read);
    return true;
  };
  const FramePoseSink on_frame = [&](const FramePose& pose, const cv::Mat& image,
                                     std::string* why) {
    ++run.frames_by_status[lights::FrameStatusName(pose.lights.status)];
    // Time of the frames the pipeline ran on (not of those it could not read).
    if (pose.lights.status != lights::FrameStatus::kInvalidImage)
      run.pipeline_ms.push_back(pose.lights.detect_ms + pose.lights.match_ms);
    if (settings.single_image &&
        pose.lights.status == lights::FrameStatus::kInvalidImage) {
      *why = pose.lights.message;
      return false;
    }
    if (csv) {
      emit(FramePoseCsvRow(pose) + "\n");
    } else {
      bool replaced = false;
      emit(io::JsonText(FramePoseJson(pose, layout, settings.all_candidates,
                                      poser.options().track),
                        -1, &replaced) +
           "\n");
      run.replaced_invalid_utf8 |= replaced;
    }
    if (!settings.annotate || !annotated || image.empty()) return true;
    std::vector<unsigned char> png;
    if (!io::EncodeImage(
            ".png", AnnotateFrame(image, poser.pipeline_camera(), layout, pose.lights),
            &png, why))
      return false;
    return annotated(AnnotatedName(pose.frame, settings.frames_are_files), png, why);
  };
  bool colour_frames = false;
  const bool to_log = settings.keep_sequence && sequence_log;
  const FramePoseSink watched = [&](const FramePose& pose, const cv::Mat& image,
                                    std::string* why) {
    colour_frames = colour_frames || pose.lights.detection.colour;
    if (to_log && !sequence_log->Add(SequenceFrameOf(pose))) {
      *why = "--report: the sequence's temporary file could not be written (disk full?)";
      return false;
    }
    return on_frame(pose, image, why);
  };
  FramesResult frames = PoseFrames(
      poser, checked, watched, settings.keep_sequence && !to_log, settings.frame_time);
  run.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.frames = frames.frames;
  run.sequence = std::move(frames.sequence);
  run.hints = Hints(run, poser.options(), layout, colour_frames);
  if (run.status != CameraFramesRunStatus::kOk) return run;  // the wrong camera
  if (frames.status == FramesStatus::kStopped) {
    run.status = CameraFramesRunStatus::kStopped;
    run.message = frames.message;
  } else if (frames.status == FramesStatus::kNoFrames) {
    run.status = CameraFramesRunStatus::kNoFrames;
    run.message = frames.message;
  }
  return run;
}

std::string CameraFramesRun::Summary() const {
  std::ostringstream line;
  line << "pose: " << frames << " frame(s) in " << std::fixed << std::setprecision(2)
       << seconds << " s";
  if (frames > 0 && !pipeline_ms.empty()) {
    std::vector<double> ms = pipeline_ms;
    std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
    const double median = ms[ms.size() / 2];
    const double worst = *std::max_element(ms.begin(), ms.end());
    line << std::setprecision(1) << " (" << 1000.0 * seconds / frames
         << " ms a frame, reading included; detection through pose: median " << median
         << " ms, worst " << worst << " ms)";
  }
  line << ":";
  for (const auto& [status, n] : frames_by_status)
    line << " " << status << " " << n << ",";
  std::string text = line.str();
  text.pop_back();
  for (const std::string& hint : hints) text += "\npose: hint: " + hint;
  return text;
}

}  // namespace dockbench::workflow

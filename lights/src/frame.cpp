#include "dockbench/lights/frame.h"

#include <chrono>

namespace dockbench::lights {
namespace {
double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
      .count();
}
}  // namespace

std::string LayoutLightColour(const Layout& layout) {
  if (layout.landmarks.empty()) return "";
  const std::string& colour = layout.landmarks.front().colour;
  for (const auto& l : layout.landmarks)
    if (l.colour != colour) return "";
  return colour == "blue" || colour == "green" || colour == "red" ? colour : "";
}

bool ChooseColourKey(const std::string& choice, const Layout& layout,
                     ColourKeyOptions* key, std::string* error) {
  key->colour = choice == "off"      ? ""
                : choice == "layout" ? LayoutLightColour(layout)
                                     : choice;
  if (choice == "layout" && key->colour.empty()) {
    if (error)
      *error =
          "colour key 'layout': the layout does not give one light colour (blue, green "
          "or red) for every "
          "light; name the colour instead";
    return false;
  }
  return key->Validate(error);
}

cv::Mat ExtractField(const cv::Mat& frame, int parity) {
  const int rows = (frame.rows - parity + 1) / 2;
  cv::Mat field(rows, frame.cols, frame.type());
  for (int r = 0; r < rows; ++r) frame.row(2 * r + parity).copyTo(field.row(r));
  return field;
}

CameraModel FieldCamera(const CameraModel& camera, int parity) {
  CameraModel c = camera;
  c.fy_px = camera.fy_px / 2.0;
  c.cy_px = (camera.cy_px - parity) / 2.0;
  c.skew_px = camera.skew_px / 2.0;
  c.height_px = (camera.height_px - parity + 1) / 2;
  return c;
}

std::optional<FramePipeline> FramePipeline::Create(const CameraModel& camera,
                                                   const Layout& layout,
                                                   const FramePipelineOptions& options,
                                                   std::string* error) {
  // k-means merging expects as many lights as the layout has unless told
  // otherwise; filled before the check, which refuses 0.
  FramePipelineOptions o = options;
  if (o.detector.merge == MergeMethod::kKMeans && o.detector.expected_lights == 0)
    o.detector.expected_lights = static_cast<int>(layout.landmarks.size());
  std::string why;
  if (!o.detector.Validate(&why)) {
    if (error) *error = "detector options: " + why;
    return std::nullopt;
  }
  auto matcher = LightMatcher::Create(camera, layout, o.match, error);
  if (!matcher) return std::nullopt;
  return FramePipeline(camera, o, std::move(*matcher));
}

FrameResult FramePipeline::Process(const cv::Mat& image) {
  FrameResult f;
  if (!image.empty() &&
      (image.cols != camera_.width_px || image.rows != camera_.height_px)) {
    f.status = DetectionStatusName(DetectionStatus::kInvalidImage);
    f.message = "image is " + std::to_string(image.cols) + "x" +
                std::to_string(image.rows) + ", the camera " +
                std::to_string(camera_.width_px) + "x" +
                std::to_string(camera_.height_px);
    f.detection.status = DetectionStatus::kInvalidImage;
    f.detection.message = f.message;
  } else {
    const auto t0 = std::chrono::steady_clock::now();
    f.detection = DetectLights(image, options_.detector, &workspace_);
    f.detect_ms = MsSince(t0);
  }
  if (f.detection.status != DetectionStatus::kOk) {
    if (f.status.empty()) {
      f.status = DetectionStatusName(f.detection.status);
      f.message = f.detection.message;
    }
    f.match.status = MatchStatus::kPartialObservation;
  } else {
    const auto t0 = std::chrono::steady_clock::now();
    f.match = matcher_.Match(f.detection.blobs, f.detection.colour,
                             options_.track ? previous_ : std::nullopt);
    f.match_ms = MsSince(t0);
    f.status = MatchStatusName(f.match.status);
    f.message = f.match.message;
  }
  if (options_.track) {
    if (f.has_pose()) {
      // The matcher's method is "track" or "ring+track" when the prediction decided.
      const bool used_prediction = f.match.method.find("track") != std::string::npos;
      f.tracking = used_prediction ? "tracked" : ever_tracked_ ? "reacquired" : "started";
      // An ambiguous frame does not seed the next: its roll is a guess.
      if (f.match.ok()) previous_ = f.match.best.cam_from_station;
      ever_tracked_ = true;
    } else {
      f.tracking = ever_tracked_ ? "lost" : "off";
      previous_.reset();
    }
  }
  return f;
}

}  // namespace dockbench::lights

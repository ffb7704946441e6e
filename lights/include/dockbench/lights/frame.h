// The per-frame pipeline: detect lights (detect.h), match them to the layout
// (match.h), and, when tracking, seed the next frame with this one's pose.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "dockbench/lights/detect.h"
#include "dockbench/lights/match.h"

namespace dockbench::lights {

struct FramePipelineOptions {
  DetectorOptions detector;
  MatchOptions match;
  // Use the previous frame's pose to seed the correspondence and to choose
  // between symmetric assignments.
  bool track = false;
  // After a pose, look again for each light the pose puts in the image but
  // the detection missed (second_look.h), and keep those the matcher's gate
  // accepts; of an ambiguous result's assignments, the one alone to gain
  // lights so becomes the result. Colour-keyed detection only.
  bool second_look = true;
};

struct FrameResult {
  // A detection status name (detect.h) when detection failed, else a match
  // status name (match.h): "ok", "ambiguous", "partial_observation", ...
  std::string status;
  std::string message;
  LightDetection detection;
  MatchResult match;
  // "off", "tracked" (matched from the prediction), "reacquired" (full
  // search while tracking), "lost" (tracking on, no pose), "started".
  std::string tracking = "off";
  double detect_ms = 0.0, match_ms = 0.0;
  // As MatchResult's: ok() unambiguous, has_pose() ok or ambiguous.
  bool ok() const { return match.ok() && detection.status == DetectionStatus::kOk; }
  bool has_pose() const {
    return match.has_pose() && detection.status == DetectionStatus::kOk;
  }
};

// The colour every light of the layout has, when it is one a colour key
// knows (blue, green, red); empty otherwise.
std::string LayoutLightColour(const Layout& layout);
// A user's colour-key choice: "off", "layout" (LayoutLightColour, an error
// when the layout has none) or a colour name, into the detector's options.
bool ChooseColourKey(const std::string& choice, const Layout& layout,
                     ColourKeyOptions* key, std::string* error);

// One field of an interlaced frame: rows parity, parity + 2, ... (parity 0:
// the even rows). Its camera maps a point to field pixels: v_field =
// (v - parity) / 2, so fy, cy and the skew halve and the distortion, which
// acts on normalized coordinates, is unchanged.
cv::Mat ExtractField(const cv::Mat& frame, int parity);
CameraModel FieldCamera(const CameraModel& camera, int parity);

class FramePipeline {
 public:
  static std::optional<FramePipeline> Create(const CameraModel& camera,
                                             const Layout& layout,
                                             const FramePipelineOptions& options,
                                             std::string* error);
  // The image must have the camera's size.
  FrameResult Process(const cv::Mat& image);
  void ResetTrack() { previous_.reset(); }

 private:
  FramePipeline(CameraModel camera, Layout layout, FramePipelineOptions options,
                LightMatcher matcher)
      : camera_(std::move(camera)),
        layout_(std::move(layout)),
        options_(std::move(options)),
        matcher_(std::move(matcher)) {}
  // The second look (FramePipelineOptions::second_look) on f's ok or
  // ambiguous match.
  void SecondLook(const cv::Mat& image, FrameResult* f) const;
  // Each light match's (ok) pose puts in the image without a blob, looked for
  // and, when the gate passes, added to *match and *blobs; how many.
  int LookAgain(const cv::Mat& image, const LightDetection& detection, MatchResult* match,
                std::vector<Blob>* blobs) const;
  CameraModel camera_;
  Layout layout_;
  FramePipelineOptions options_;
  LightMatcher matcher_;
  std::optional<Rigid3d> previous_;
  bool ever_tracked_ = false;
  DetectorWorkspace workspace_;
};

}  // namespace dockbench::lights

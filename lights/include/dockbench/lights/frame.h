// The per-frame pipeline: detect lights (detect.h), match them to the layout
// (match.h), and, when tracking, seed the next frame with this one's pose.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <ostream>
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
  // A station's lights are emitters: one the pose puts in clear view is in
  // the image. An assignment whose pose puts more unseen lights there than
  // this fraction of the lights it matched is not the station (a
  // checkerboard's white squares, a lamp-lit wall) and gives no pose
  // (status unseen_lights; unseen_lights.h). Negative: no such check.
  double max_unseen_per_seen = 0.25;
  // An ambiguous result whose alternatives put the station further apart
  // than this fraction of its range, or its axis more than this many
  // degrees, gives no pose (status undecided; ambiguity_spread.h): a
  // vehicle cannot steer by one of several places metres apart. The
  // relabelings of a symmetric ring agree on both and stay ambiguous with
  // a pose. Negative: no such test.
  double max_ambiguous_offset = 0.10;
  double max_ambiguous_axis_deg = 10.0;
};

// A frame's outcome: its detection's status when detection failed, else its
// match's. Printed by FrameStatusName with the detection's and the match's
// own names ("ok", "ambiguous", "no_lights", "invalid_image", ...).
enum class FrameStatus {
  kOk,
  kAmbiguous,               // MatchStatus::kAmbiguous
  kPartialObservation,      // MatchStatus::kPartialObservation
  kNoConsistentAssignment,  // MatchStatus::kNoConsistentAssignment
  kInvalidInput,            // MatchStatus::kInvalidInput
  kUnseenLights,            // MatchStatus::kUnseenLights
  kUndecided,               // MatchStatus::kUndecided
  kInvalidOptions,          // DetectionStatus::kInvalidOptions
  kInvalidImage,            // DetectionStatus::kInvalidImage (also unreadable)
  kInvalidRoi,              // DetectionStatus::kInvalidRoi
  kNoLights,                // DetectionStatus::kNoLights
  kSaturated,               // DetectionStatus::kSaturated
};
const char* FrameStatusName(FrameStatus status);
// Its shared outcome (pose/outcome.h): its detection's or its match's.
Outcome OutcomeOf(FrameStatus status);
FrameStatus FrameStatusOf(DetectionStatus status);
FrameStatus FrameStatusOf(MatchStatus status);

// Where a tracked frame's identities came from.
enum class TrackingState {
  kOff,         // tracking off, or on and never had a pose
  kStarted,     // the first pose while tracking
  kTracked,     // matched from the prediction
  kReacquired,  // full search while tracking, after a loss
  kLost,        // tracking on, no pose
};
const char* TrackingStateName(TrackingState state);
// The names, for messages and test failures.
std::ostream& operator<<(std::ostream& out, FrameStatus status);
std::ostream& operator<<(std::ostream& out, TrackingState state);

struct FrameResult {
  FrameStatus status = FrameStatus::kNoConsistentAssignment;
  std::string message;
  LightDetection detection;
  MatchResult match;
  TrackingState tracking = TrackingState::kOff;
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
// A user's colour-key choice: off, the layout's (LayoutLightColour, an error
// when the layout has none), auto (the layout's when it gives one, else off;
// a frame where the key finds no light is detected by the threshold) or a
// colour.
enum class ColourKeyChoice { kOff, kLayout, kBlue, kGreen, kRed, kAuto };
// "off", "layout", "blue", "green", "red", "auto".
const char* ColourKeyChoiceName(ColourKeyChoice choice);
// The choice into the detector's options.
bool ChooseColourKey(ColourKeyChoice choice, const Layout& layout, ColourKeyOptions* key,
                     std::string* error);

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

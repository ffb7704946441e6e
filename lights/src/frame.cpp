#include "dockbench/lights/frame.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "attitude_check.h"
#include "dockbench/lights/ambiguity_spread.h"
#include "dockbench/lights/second_look.h"
#include "dockbench/lights/unseen_lights.h"

namespace dockbench::lights {

const char* FrameStatusName(FrameStatus status) {
  switch (status) {
    case FrameStatus::kOk:
      return MatchStatusName(MatchStatus::kOk);
    case FrameStatus::kAmbiguous:
      return MatchStatusName(MatchStatus::kAmbiguous);
    case FrameStatus::kPartialObservation:
      return MatchStatusName(MatchStatus::kPartialObservation);
    case FrameStatus::kNoConsistentAssignment:
      return MatchStatusName(MatchStatus::kNoConsistentAssignment);
    case FrameStatus::kInvalidInput:
      return MatchStatusName(MatchStatus::kInvalidInput);
    case FrameStatus::kUnseenLights:
      return MatchStatusName(MatchStatus::kUnseenLights);
    case FrameStatus::kUndecided:
      return MatchStatusName(MatchStatus::kUndecided);
    case FrameStatus::kInvalidOptions:
      return DetectionStatusName(DetectionStatus::kInvalidOptions);
    case FrameStatus::kInvalidImage:
      return DetectionStatusName(DetectionStatus::kInvalidImage);
    case FrameStatus::kInvalidRoi:
      return DetectionStatusName(DetectionStatus::kInvalidRoi);
    case FrameStatus::kNoLights:
      return DetectionStatusName(DetectionStatus::kNoLights);
    case FrameStatus::kSaturated:
      return DetectionStatusName(DetectionStatus::kSaturated);
  }
  return "unknown";
}

FrameStatus FrameStatusOf(DetectionStatus status) {
  switch (status) {
    case DetectionStatus::kOk:
      return FrameStatus::kOk;
    case DetectionStatus::kInvalidOptions:
      return FrameStatus::kInvalidOptions;
    case DetectionStatus::kInvalidImage:
      return FrameStatus::kInvalidImage;
    case DetectionStatus::kInvalidRoi:
      return FrameStatus::kInvalidRoi;
    case DetectionStatus::kNoLights:
      return FrameStatus::kNoLights;
    case DetectionStatus::kSaturated:
      return FrameStatus::kSaturated;
  }
  return FrameStatus::kInvalidInput;
}

FrameStatus FrameStatusOf(MatchStatus status) {
  switch (status) {
    case MatchStatus::kOk:
      return FrameStatus::kOk;
    case MatchStatus::kAmbiguous:
      return FrameStatus::kAmbiguous;
    case MatchStatus::kPartialObservation:
      return FrameStatus::kPartialObservation;
    case MatchStatus::kNoConsistentAssignment:
      return FrameStatus::kNoConsistentAssignment;
    case MatchStatus::kInvalidInput:
      return FrameStatus::kInvalidInput;
    case MatchStatus::kUnseenLights:
      return FrameStatus::kUnseenLights;
    case MatchStatus::kUndecided:
      return FrameStatus::kUndecided;
  }
  return FrameStatus::kInvalidInput;
}

std::ostream& operator<<(std::ostream& out, FrameStatus status) {
  return out << FrameStatusName(status);
}

std::ostream& operator<<(std::ostream& out, TrackingState state) {
  return out << TrackingStateName(state);
}

const char* TrackingStateName(TrackingState state) {
  switch (state) {
    case TrackingState::kOff:
      return "off";
    case TrackingState::kStarted:
      return "started";
    case TrackingState::kTracked:
      return "tracked";
    case TrackingState::kReacquired:
      return "reacquired";
    case TrackingState::kLost:
      return "lost";
  }
  return "unknown";
}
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

const char* ColourKeyChoiceName(ColourKeyChoice choice) {
  switch (choice) {
    case ColourKeyChoice::kOff:
      return "off";
    case ColourKeyChoice::kLayout:
      return "layout";
    case ColourKeyChoice::kBlue:
      return "blue";
    case ColourKeyChoice::kGreen:
      return "green";
    case ColourKeyChoice::kRed:
      return "red";
    case ColourKeyChoice::kAuto:
      return "auto";
  }
  return "?";
}

bool ChooseColourKey(ColourKeyChoice choice, const Layout& layout, ColourKeyOptions* key,
                     std::string* error) {
  key->colour = choice == ColourKeyChoice::kOff ? ""
                : choice == ColourKeyChoice::kLayout || choice == ColourKeyChoice::kAuto
                    ? LayoutLightColour(layout)
                    : ColourKeyChoiceName(choice);
  key->fall_back_to_threshold = choice == ColourKeyChoice::kAuto;
  if (choice == ColourKeyChoice::kLayout && key->colour.empty()) {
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
  // A NaN limit would turn its test off silently (every comparison false).
  for (const auto& [value, name] :
       {std::pair{o.max_unseen_per_seen, "max_unseen_per_seen"},
        std::pair{o.max_ambiguous_offset, "max_ambiguous_offset"},
        std::pair{o.max_ambiguous_axis_deg, "max_ambiguous_axis_deg"}})
    if (!std::isfinite(value)) {
      if (error) *error = std::string(name) + ": must be finite (negative turns it off)";
      return std::nullopt;
    }
  auto matcher = LightMatcher::Create(camera, layout, o.match, error);
  if (!matcher) return std::nullopt;
  return FramePipeline(camera, layout, o, std::move(*matcher));
}

int FramePipeline::LookAgain(const cv::Mat& image, const LightDetection& detection,
                             MatchResult* match, std::vector<Blob>* blobs) const {
  const auto& landmarks = layout_.landmarks;
  int added = 0;
  for (int l = 0; l < static_cast<int>(landmarks.size()); ++l) {
    const LightAssignment& best = match->best;
    if (best.blob_of_light[l] >= 0) continue;
    const Eigen::Vector3d p_cam =
        best.cam_from_station * landmarks[l].position_in_station_mm;
    if (!(p_cam.z() > 0.0)) continue;
    const auto predicted = Project(camera_, p_cam);
    if (!predicted) continue;
    // The window: three times the light's pixel uncertainty, the fit's own
    // residuals and the stated layout error at the light's depth.
    const double layout_px = camera_.fx_px * options_.match.layout_sigma_mm / p_cam.z();
    const double radius_px =
        std::clamp(3.0 * std::hypot(best.rms_px, layout_px), 8.0, 48.0);
    std::optional<Blob> found =
        FindKeyedLightNear(image, options_.detector, detection, *predicted, radius_px);
    if (!found) continue;
    // A blob the detection gave there already had its chance in the match.
    bool taken = false;
    for (const Blob& b : *blobs)
      taken = taken || (b.bbox & found->bbox).area() > 0 ||
              (b.centroid_px - found->centroid_px).norm() < 3.0;
    if (taken) continue;
    blobs->push_back(*found);
    std::optional<MatchResult> extended = matcher_.Extend(
        *blobs, detection.colour, *match, {{l, static_cast<int>(blobs->size()) - 1}});
    if (extended) {
      *match = std::move(*extended);
      ++added;
    } else {
      blobs->pop_back();
    }
  }
  return added;
}

void FramePipeline::SecondLook(const cv::Mat& image, FrameResult* f) const {
  if (f->match.ok()) {
    std::vector<Blob> blobs = f->detection.blobs;
    if (LookAgain(image, f->detection, &f->match, &blobs) > 0)
      f->detection.blobs = std::move(blobs);
    return;
  }
  if (f->match.status != MatchStatus::kAmbiguous) return;
  // Assignments that explain the image equally well predict their missing
  // lights in different places: the one whose predictions are there, alone,
  // explains more of the image, which the matcher ranks first.
  std::vector<LightAssignment> candidates = {f->match.best};
  candidates.insert(candidates.end(), f->match.alternatives.begin(),
                    f->match.alternatives.end());
  int most = 0, with_most = 0;
  MatchResult chosen;
  std::vector<Blob> chosen_blobs;
  for (const LightAssignment& a : candidates) {
    MatchResult m = f->match;
    m.status = MatchStatus::kOk;
    m.best = a;
    m.alternatives.clear();
    std::vector<Blob> blobs = f->detection.blobs;
    const int added = LookAgain(image, f->detection, &m, &blobs);
    if (added > most) {
      most = added;
      with_most = 1;
      chosen = std::move(m);
      chosen_blobs = std::move(blobs);
    } else if (added == most && added > 0) {
      ++with_most;
    }
  }
  if (with_most != 1) return;
  chosen.message = "the second look decided between " +
                   std::to_string(candidates.size()) +
                   " assignments: " + std::to_string(most) +
                   " more light(s) where this one "
                   "puts them";
  f->match = std::move(chosen);
  f->detection.blobs = std::move(chosen_blobs);
}

FrameResult FramePipeline::Process(const cv::Mat& image) {
  FrameResult f;
  if (!image.empty() &&
      (image.cols != camera_.width_px || image.rows != camera_.height_px)) {
    f.status = FrameStatus::kInvalidImage;
    f.message = "the image is " + std::to_string(image.cols) + " x " +
                std::to_string(image.rows) + " px, the camera file's " +
                std::to_string(camera_.width_px) + " x " +
                std::to_string(camera_.height_px) + " px";
    f.detection.status = DetectionStatus::kInvalidImage;
    f.detection.message = f.message;
  } else {
    const auto t0 = std::chrono::steady_clock::now();
    f.detection = DetectLights(image, options_.detector, &workspace_);
    f.detect_ms = MsSince(t0);
  }
  if (f.detection.status != DetectionStatus::kOk) {
    f.status = FrameStatusOf(f.detection.status);
    f.message = f.detection.message;
    f.match.status = MatchStatus::kPartialObservation;
  } else {
    const auto t0 = std::chrono::steady_clock::now();
    f.match = matcher_.Match(f.detection.blobs, f.detection.colour,
                             options_.track ? previous_ : std::nullopt);
    if (options_.second_look && f.detection.colour_keyed) SecondLook(image, &f);
    if (options_.max_unseen_per_seen >= 0.0 && f.match.has_pose())
      RefuseUnseenLights(camera_, layout_, f.detection.blobs,
                         options_.max_unseen_per_seen, &f.match);
    internal::RefuseBeyondAttitudePrior(options_.match, &f.match);
    RefuseUndecided(layout_, options_.max_ambiguous_offset,
                    options_.max_ambiguous_axis_deg, &f.match);
    f.match_ms = MsSince(t0);
    f.status = FrameStatusOf(f.match.status);
    f.message = f.match.message;
  }
  if (options_.track) {
    if (f.has_pose()) {
      // The matcher's method is "track" or "ring+track" when the prediction decided.
      const bool used_prediction = f.match.method.find("track") != std::string::npos;
      f.tracking = used_prediction ? TrackingState::kTracked
                   : ever_tracked_ ? TrackingState::kReacquired
                                   : TrackingState::kStarted;
      // An ambiguous frame does not seed the next: its roll is a guess.
      if (f.match.ok()) previous_ = f.match.best.cam_from_station;
      ever_tracked_ = true;
    } else {
      f.tracking = ever_tracked_ ? TrackingState::kLost : TrackingState::kOff;
      previous_.reset();
    }
  }
  return f;
}

}  // namespace dockbench::lights

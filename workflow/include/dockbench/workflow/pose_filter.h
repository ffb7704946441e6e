// `dockbench pose --filter`: the tracker (track/tracker.h) over a pose
// run's frames, camera frames or labelled pixels, with each frame's time
// from --fps (or the frames' own: a video's rate, a pixels file's time_s);
// and the filter's part of a frame's JSON and CSV.
#pragma once

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>

#include "dockbench/io/observations_io.h"
#include "dockbench/io/pose_writer.h"
#include "dockbench/lights/frame.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/layout.h"
#include "dockbench/track/history.h"
#include "dockbench/track/tracker.h"
#include "dockbench/workflow/pose_request.h"

namespace dockbench::workflow {

// The request's filter options as the tracker takes them (the layout's
// sigma is --layout-sigma's); nullopt and *error naming the flag (or
// keyword) otherwise.
std::optional<track::TrackerOptions> TrackerOptionsOf(const PoseOptions& options,
                                                      bool by_keyword,
                                                      std::string* error);

class PoseFilter {
 public:
  // frame_stride: a video's frames taken (each stride-th), so that a frame's
  // time is its number / fps. fps: options.fps when given, else the
  // source's own rate (a video's), else 0, which only a run whose frames
  // carry their times may have (frames_have_times: a pixels file).
  // by_keyword: messages name Python's keywords (fps, times_s), not flags.
  static std::optional<PoseFilter> Create(const CameraModel& camera, const Layout& layout,
                                          const PoseOptions& options, int frame_stride,
                                          std::string* error, double source_fps = 0.0,
                                          bool frames_have_times = false,
                                          bool by_keyword = false);
  // A camera frame's lights: every usable blob, named by the prediction; the
  // pipeline's identities and pose, when it is unambiguous, start a track.
  // At time_s when given, else at the frame's number / fps. With the image
  // and a colour-keyed detection (LookWith), each light the track puts in
  // the image where no blob lies is looked for there first (the second
  // look's FindKeyedLightNear, lights/second_look.h): a found core is one
  // more blob, after the detection's, for the gate to take or refuse.
  track::TrackStep Step(const lights::FrameResult& frame,
                        std::optional<double> time_s = std::nullopt,
                        const std::string& name = "", const cv::Mat& image = cv::Mat());
  // The detector's options the look measures a core with (the pipeline's).
  void LookWith(const lights::DetectorOptions& detector) { detector_ = detector; }
  // Labelled pixels: their ids, gated, at --pixel-sigma; the frame's own
  // unambiguous pose (the record's) starts a track. At its time_s, else at
  // its number / fps; nullopt and *error ("frame 'f' has no time_s ...")
  // with neither.
  std::optional<track::TrackStep> Step(const io::FrameObservation& frame,
                                       const io::PoseRecord& record, std::string* error);
  const track::Tracker& tracker() const { return tracker_; }

  // For the offline smoother (`pose --smooth FILE`): every step's record and
  // frame name kept in temporary files from now on; false and *error when
  // they cannot be made.
  bool KeepHistory(std::string* error);
  // The smoothed track, a frame a line in order, as CSV (the header first)
  // or JSON lines {"frame": name, "smoothed": FilterStateJson or null};
  // false and *error when the history cannot be read back.
  bool WriteSmoothed(std::ostream& out, bool csv, std::string* error) const;

 private:
  PoseFilter(track::Tracker tracker, double interval_s, double pixel_sigma_px,
             bool by_keyword)
      : tracker_(std::move(tracker)),
        interval_s_(interval_s),
        pixel_sigma_px_(pixel_sigma_px),
        by_keyword_(by_keyword) {}
  double NextTime() { return interval_s_ * frames_++; }
  void Remember(const std::string& name);
  // Step's look where the track puts a light no blob lies near.
  void LookAtThePrediction(const lights::FrameResult& frame, const cv::Mat& image,
                           double time_s, std::vector<track::TrackBlob>* blobs);
  track::Tracker tracker_;
  double interval_s_ = 0.0;
  double pixel_sigma_px_ = 0.0;
  bool by_keyword_ = false;
  long long frames_ = 0;
  // With KeepHistory: the records (shared: a PoseFilter is copied out of
  // Create) and the names, length-prefixed, in temporary files.
  std::shared_ptr<track::TrackHistory> history_;
  std::shared_ptr<std::FILE> names_;
  bool names_ok_ = true;
  std::optional<lights::DetectorOptions> detector_;
  // Lights the look at the prediction found (for a run's summary).
  long long looked_found_ = 0;

 public:
  long long found_at_prediction() const { return looked_found_; }
};

// The "filter" object of a frame's JSON: status, time, the filtered pose
// (as a pose's JSON), the camera's position, velocity and turn rate, the
// pose's covariance and 1-sigma, the NIS and its dof, each associated light
// (used or refused by the gate) and the blobs no gate took.
nlohmann::json FilterJson(const track::TrackStep& step);
// A state's part of it (time, pose, velocity, rate, covariance, sigmas): a
// smoothed state's JSON.
nlohmann::json FilterStateJson(const track::TrackState& state);
// The filter's CSV columns, each starting with a comma (header with no
// newline).
std::string FilterCsvHeader();
std::string FilterCsvColumns(const track::TrackStep& step);

}  // namespace dockbench::workflow

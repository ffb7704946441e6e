// Pose from camera frames, the workflow `dockbench pose --image / --images /
// --video` runs: per frame, take the field (interlaced video), detect and
// match the lights (frame.h), track, and add the camera's navigation fix
// when the station's survey is known. The options are the request's
// (pose_request.h), those of camera frames.
#pragma once

#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dockbench/io/frame_reader.h"
#include "dockbench/io/pose_writer.h"
#include "dockbench/lights/frame.h"
#include "dockbench/lights/sequence_report.h"
#include "dockbench/navigation/survey.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/refine.h"
#include "dockbench/workflow/pose_filter.h"
#include "dockbench/workflow/pose_request.h"

namespace dockbench::workflow {

// The pipeline's options from the request's (all but field and survey,
// which FramePoser applies around the pipeline); nullopt with *error naming
// the option otherwise. The layout fit (layout_fit.h) takes the same.
std::optional<lights::FramePipelineOptions> PipelineOptionsOf(const CameraModel& camera,
                                                              const Layout& layout,
                                                              const PoseOptions& options,
                                                              std::string* error);

// One frame's outcome.
struct FramePose {
  std::string frame;  // the reader's name for it
  lights::FrameResult lights;
  std::vector<int> matched_ids;  // layout ids of the matched lights, layout order
  std::optional<navigation::NavigationFix> navigation;
  std::optional<track::TrackStep> filter;  // with --filter
  bool ok() const { return lights.ok(); }
  bool has_pose() const { return lights.has_pose(); }
};

class FramePoser {
 public:
  // Errors name the option: "--roi: 200x100+1200+0 is not inside the
  // 1280x960 image"; the survey file's own errors as io's readers say them.
  // frame_stride: a video's every Nth frame, and source_fps its own rate
  // (0: none), for the filter's times (pose_filter.h); frames_have_times:
  // each frame will come with its time (no rate needed).
  static std::optional<FramePoser> Create(const CameraModel& camera, const Layout& layout,
                                          const PoseOptions& options, std::string* error,
                                          int frame_stride = 1, double source_fps = 0.0,
                                          bool frames_have_times = false);
  // `image` as read (a full frame; the field is taken here). A non-empty
  // read_error (the reader's) gives status "invalid_image" and that message.
  // pipeline_image, when given, receives the image the pipeline saw (the
  // field with field even or odd), which AnnotateFrame draws on. time_s:
  // the frame's own time for the filter (a caller's clock), else its number
  // / fps.
  FramePose Process(const std::string& frame, const cv::Mat& image,
                    const std::string& read_error = "", cv::Mat* pipeline_image = nullptr,
                    std::optional<double> time_s = std::nullopt);
  // The camera of the frames, as given.
  const CameraModel& camera() const { return camera_; }
  // The camera the pipeline poses with: the field's with field even or odd.
  const CameraModel& pipeline_camera() const { return pipeline_camera_; }
  const Layout& layout() const { return layout_; }
  const PoseOptions& options() const { return options_; }
  // The filter with --filter (pose_filter.h), else nullptr.
  PoseFilter* filter() { return filter_ ? &*filter_ : nullptr; }

 private:
  FramePoser(CameraModel camera, CameraModel pipeline_camera, Layout layout,
             PoseOptions options, std::optional<navigation::StationSurvey> survey,
             lights::FramePipeline pipeline, int field_parity,
             std::optional<PoseFilter> filter)
      : camera_(std::move(camera)),
        pipeline_camera_(std::move(pipeline_camera)),
        layout_(std::move(layout)),
        options_(std::move(options)),
        survey_(std::move(survey)),
        pipeline_(std::move(pipeline)),
        field_parity_(field_parity),
        filter_(std::move(filter)) {}
  CameraModel camera_, pipeline_camera_;
  Layout layout_;
  PoseOptions options_;
  std::optional<navigation::StationSurvey> survey_;
  lights::FramePipeline pipeline_;
  int field_parity_ = -1;
  std::optional<PoseFilter> filter_;
};

// The frame loop: every frame of `next` through `poser`, each handed to
// `on_frame` (with the image the pipeline saw) as it is done; `on_frame` returns false
// with *error to stop the run. keep_sequence collects what a sequence report
// (lights/sequence_report.h) needs.
enum class FramesStatus {
  kOk,
  kNoFrames,  // the reader gave no frame
  kStopped,   // on_frame returned false
};
struct FramesResult {
  FramesStatus status = FramesStatus::kOk;
  std::string message;
  int frames = 0;
  std::vector<lights::SequenceFrame> sequence;  // with keep_sequence
  bool ok() const { return status == FramesStatus::kOk; }
};
using FramePoseSink =
    std::function<bool(const FramePose& pose, const cv::Mat& image, std::string* error)>;
// A frame's own time by its name (a video's presentation time, a times
// file's), nullopt when it has none: the filter then counts from the rate.
using FrameTimeOf = std::function<std::optional<double>(const std::string& name)>;
FramesResult PoseFrames(FramePoser& poser, const io::FrameReader& next,
                        const FramePoseSink& on_frame, bool keep_sequence,
                        const FrameTimeOf& time_of = {});

// A frame's entry of the sequence report: the pipeline's, and the filter's
// state and NIS with --filter.
lights::SequenceFrame SequenceFrameOf(const FramePose& pose);

// What `dockbench pose` prints for a frame of camera frames: the pose
// record (pose_writer.h) with the pipeline's status, the detection, the
// assignment, the measured centre of every matched light and unmatched blob,
// tracking and the navigation fix.
io::PoseRecord PoseRecordFromFrame(const FramePose& pose);
nlohmann::json FramePoseJson(const FramePose& pose, const Layout& layout,
                             bool all_candidates, bool track);
// The CSV header (with its newline): PoseCsvHeader's columns, then blobs,
// matched ids, unmatched blobs, tracking and the navigation fix; with
// filter, the filter's (pose_filter.h).
std::string FramePoseCsvHeader(bool filter = false);
std::string FramePoseCsvRow(const FramePose& pose);

// The frame drawn for a human: blobs (yellow; orange, thicker: found by the
// second look), rejected ones (grey), unmatched ones (red cross), matched
// ones with their light id (outlined, readable on a halo), the layout
// reprojected at the pose (green) and the station axes (x red, y green, z
// blue, 300 mm); the status with the pose's lights, RMS and chi-square (or
// the reason for no pose) top left, a legend with the rejections' reasons
// bottom left. `camera` is the pipeline's (FramePoser::pipeline_camera). A
// BGR 8-bit image.
cv::Mat AnnotateFrame(const cv::Mat& image, const CameraModel& camera,
                      const Layout& layout, const lights::FrameResult& result);

}  // namespace dockbench::workflow

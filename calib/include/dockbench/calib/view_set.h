// Detection of a calibration target over many images or video frames, with
// the detection cache: what calib-air and calib-water run before they solve,
// callable from any program. Returns a status, never throws.
#pragma once

#include <functional>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "dockbench/calib/calibrate.h"
#include "dockbench/calib/detect.h"
#include "dockbench/calib/target.h"
#include "dockbench/io/frame_reader.h"

namespace dockbench::calib {

enum class ViewSetStatus {
  kOk,
  kCacheUnreadable,  // the cache file exists but cannot be used
  kNoImages,         // the folder or glob names no image
  kUnreadableInput,  // an image or frame cannot be read (or no frame decoded)
  kSizeMismatch,     // the images do not all have one size
  kTooFewViews,      // the target was found in fewer than 3
};
// Its shared outcome (pose/outcome.h).
Outcome OutcomeOf(ViewSetStatus status);

struct ViewSetOptions {
  DetectionOptions detection;
  // Detection cache (JSON; detection_cache.h): empty for none. Read here;
  // the updated cache comes back in ViewSet::cache_json for the caller to
  // write with its other outputs.
  std::string cache_path;
  // Called before each image or frame: index from 0, total (-1 when a video
  // does not say), and the image's or frame's name.
  std::function<void(int index, int total, const std::string& name)> progress;
};

// The detections of every image or frame, the views with the target, and
// the image size they share.
struct ViewSet {
  ViewSetStatus status = ViewSetStatus::kOk;
  std::string message;     // why not ok, naming the file
  std::string cache_note;  // why a cache was (partly) not used; empty otherwise
  std::vector<ViewDetection> all;
  std::vector<CalibrationView> views;
  std::vector<int> detection_of_view;  // index into `all` of each view
  int width_px = 0, height_px = 0;
  int cached = 0;          // detections taken from the cache
  std::string cache_json;  // the updated cache (empty without cache_path)
  bool ok() const { return status == ViewSetStatus::kOk; }
};

// Images of a folder or glob (ListImages); `source` names them in messages.
ViewSet DetectViewsInImages(const std::string& folder_or_glob,
                            const CalibrationTarget& target,
                            const ViewSetOptions& options);

// Frames from `next` (false at the end; an empty image with *error set for
// a frame that cannot be decoded); `stamp` identifies the video's content for
// the cache (FileStamp of the file).
ViewSet DetectViewsInFrames(const io::FrameReader& next, int total_frames,
                            const std::string& source, const std::string& stamp,
                            const CalibrationTarget& target,
                            const ViewSetOptions& options);

}  // namespace dockbench::calib

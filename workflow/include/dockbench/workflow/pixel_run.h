// `dockbench pose --pixels` as one job: each labelled frame posed
// (pose_pixels.h) and, with the request's filter, filtered in order
// (pose_filter.h). The command line streams a file through PosePixelStream;
// the Python module poses its frames with a PixelPoser. One place for both,
// so that a frame's pose and filter step are the same wherever it comes from.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "dockbench/io/observations_io.h"
#include "dockbench/io/pose_writer.h"
#include "dockbench/workflow/pose_filter.h"
#include "dockbench/workflow/pose_pixels.h"
#include "dockbench/workflow/pose_request.h"
#include "dockbench/workflow/pose_run.h"

namespace dockbench::workflow {

struct PixelFrameResult {
  io::PoseRecord record;
  std::optional<track::TrackStep> filtered;  // with the request's filter
};

class PixelPoser {
 public:
  // The request's options checked (CheckPixelPoseOptions) and, with
  // options.filter, its filter made (frames carry their times or --fps
  // gives them). source and layout_name label the messages (the pixels
  // file, the layout file); by_keyword: they name Python's keywords.
  static std::optional<PixelPoser> Create(const CameraModel& camera, const Layout& layout,
                                          const PoseOptions& options, std::string source,
                                          std::string layout_name, bool by_keyword,
                                          std::string* error);
  // One frame, in order; nullopt and *error ("<source>: ...") when its ids
  // are not the layout's or the filter cannot place it in time.
  std::optional<PixelFrameResult> Process(const io::FrameObservation& frame,
                                          std::string* error);
  PoseFilter* filter() { return filter_ ? &*filter_ : nullptr; }

 private:
  PixelPoser(const CameraModel& camera, const Layout& layout, PixelPoseOptions options,
             std::optional<PoseFilter> filter, std::string source,
             std::string layout_name)
      : camera_(&camera),
        layout_(&layout),
        options_(std::move(options)),
        filter_(std::move(filter)),
        source_(std::move(source)),
        layout_name_(std::move(layout_name)) {}
  const CameraModel* camera_;
  const Layout* layout_;
  PixelPoseOptions options_;
  std::optional<PoseFilter> filter_;
  std::string source_, layout_name_;
};

// The next frame into *frame; false at the end, or with *error set.
using ObservationReader = std::function<bool(io::FrameObservation*, std::string*)>;

struct PixelStreamSettings {
  PoseOutputFormat format = PoseOutputFormat::kJson;
  bool all_candidates = false;  // JSON: every candidate, not the best alone
};

struct PixelStreamRun {
  int frames = 0;
  // A frame name was not UTF-8: the JSON output has U+FFFD for its invalid
  // bytes (io/json_text.h).
  bool replaced_invalid_utf8 = false;
};

// Every frame next gives, posed and written to text as it comes (the CSV
// header first, then a line a frame, newline-ended): flat memory whatever
// the number of frames. nullopt and *error at the first frame that fails,
// or when next fails.
std::optional<PixelStreamRun> PosePixelStream(PixelPoser& poser,
                                              const ObservationReader& next,
                                              const PixelStreamSettings& settings,
                                              const TextSink& text, std::string* error);

}  // namespace dockbench::workflow

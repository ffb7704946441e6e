// `dockbench pose` on camera frames as one call: every frame of a reader
// through a FramePoser into the JSON lines or CSV rows the command prints,
// the annotated frames, what a sequence report needs, and the run's summary
// (statuses and time per frame). The command line gives it a reader (files
// or video) and stages what it returns; nothing here writes a file.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "dockbench/io/frame_reader.h"
#include "dockbench/lights/sequence_log.h"
#include "dockbench/lights/sequence_report.h"
#include "dockbench/workflow/pose_frames.h"

namespace dockbench::workflow {

enum class PoseOutputFormat { kJson, kCsv };

struct CameraFramesRunSettings {
  PoseOutputFormat format = PoseOutputFormat::kJson;
  bool all_candidates = false;  // JSON: every candidate, not the best alone
  bool annotate = false;        // hand each frame, drawn, to the annotated sink
  bool keep_sequence = false;   // for a sequence report
  // One image, not a sequence: a frame that cannot be read is the run's
  // error, not a frame's status.
  bool single_image = false;
  // Frames named by file (their stem names the annotated frame) rather than
  // by a video's frame number.
  bool frames_are_files = true;
  std::string camera_path;  // names the camera file in the wrong-camera error
  FrameTimeOf frame_time;   // each frame's own time, when the source has them
};

// An annotated frame: its file name ("<frame>.png") and its PNG bytes; false
// and *error stop the run.
using AnnotatedFrameSink =
    std::function<bool(const std::string& file_name,
                       const std::vector<unsigned char>& png, std::string* error)>;
// The output's text as the run makes it (the CSV header, then a line a
// frame), for a caller that writes it as it goes: with one, the run's
// `output` stays empty and the memory flat in the number of frames.
using TextSink = std::function<void(const std::string& text)>;
// With keep_sequence and a SequenceLog (opened), the sequence goes into the
// log, not the run's `sequence`: a few numbers a frame in memory.
// Frames read so far (from 1), for a progress display.
using FrameProgress = std::function<void(int frames_read)>;

enum class CameraFramesRunStatus {
  kOk,
  kWrongCamera,  // the first frame is not the camera's size: the user's mistake
  kNoFrames,     // the reader gave no frame
  kStopped,      // a sink failed, or the single image could not be read
};

struct CameraFramesRun {
  CameraFramesRunStatus status = CameraFramesRunStatus::kOk;
  std::string message;
  int frames = 0;
  std::string output;  // the JSON lines or the CSV (header first), newline-ended;
                       // empty with a TextSink, which got it
  // A frame name was not UTF-8: the JSON output has U+FFFD for its invalid
  // bytes (io/json_text.h).
  bool replaced_invalid_utf8 = false;
  std::map<std::string, int> frames_by_status;  // by printed name
  std::vector<lights::SequenceFrame> sequence;  // with keep_sequence and no log
  double seconds = 0.0;                         // wall time, reading included
  std::vector<double> pipeline_ms;              // per frame read: detection through pose
  // When most frames have no pose or are ambiguous: the documented options
  // that would likely cure it, each a sentence naming the option.
  std::vector<std::string> hints;
  bool ok() const { return status == CameraFramesRunStatus::kOk; }
  // "pose: 30 frame(s) in 0.31 s (10.2 ms a frame; detection through pose:
  // median 2.1 ms, worst 9.8 ms): ok 28, ambiguous 2", then a line per hint.
  std::string Summary() const;
};

CameraFramesRun PoseCameraFrames(FramePoser& poser, const io::FrameReader& next,
                                 const CameraFramesRunSettings& settings,
                                 const AnnotatedFrameSink& annotated = {},
                                 const FrameProgress& progress = {},
                                 const TextSink& text = {},
                                 lights::SequenceLog* sequence_log = nullptr);

}  // namespace dockbench::workflow

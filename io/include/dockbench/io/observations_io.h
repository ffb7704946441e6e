// Landmark pixels per frame, as `dockbench pose` reads them.
//
// CSV (long format, one landmark per row, header required, '#' comments):
//   frame,id,u,v
//   f0001,0,812.4,455.1
// JSON lines (one frame per line):
//   {"frame": "f0001", "pixels": {"0": [812.4, 455.1], "1": [...]}}
// A frame may list any subset of the layout's landmarks. A frame may give
// its time (seconds; what `pose --filter` tracks by): a `time_s` column,
// the same on each of its rows, or a "time_s" number; all frames or none.
// A frame's rows (or lines) are consecutive: the file is read as a stream, one frame at a
// time, so that its length costs time and not memory (a frame named again after another
// frame is refused, naming the line).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <istream>
#include <memory>
#include <optional>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

namespace dockbench::io {

struct FrameObservation {
  std::string frame_id;
  std::vector<int> landmark_ids;
  std::vector<Eigen::Vector2d> pixels_px;
  std::optional<double> time_s;  // the file's, when it gives times
};

// The frames of a text, one at a time; what the parsers below collect.
class ObservationStream {
 public:
  enum class Format { kCsv, kJsonLines };
  // `source` names the text in messages ("<source>:<line>: <reason>").
  ObservationStream(std::unique_ptr<std::istream> in, Format format, std::string source);
  // Opens a file, format by extension: .csv, or .jsonl / .ndjson / .json.
  // nullptr and *error "<path>: <reason>" when it cannot be read.
  static std::unique_ptr<ObservationStream> Open(const std::string& path,
                                                 std::string* error);
  // The next frame: true and *frame; false at the end (*error empty) or on
  // bad input (*error "<source>:<line>: <reason>", or the file's lack of
  // frames). No frame at all is an error.
  bool Next(FrameObservation* frame, std::string* error);
  int frames_read() const { return frames_read_; }

 private:
  // One CSV row or one JSON line: a frame's id and the pixels it gives;
  // consecutive records of one frame are that frame.
  struct Record {
    std::string frame;
    std::vector<std::pair<int, Eigen::Vector2d>> pixels;
    std::optional<double> time_s;
  };
  bool ReadLine(std::string* line, std::string* why);
  bool ReadRecord(Record* record, std::string* why);
  bool ReadCsvRecord(Record* record, std::string* why);
  bool ReadJsonRecord(Record* record, std::string* why);
  bool NextFrame(FrameObservation* frame, std::string* why);
  bool Add(FrameObservation* frame, int id, const Eigen::Vector2d& px, std::string* why);
  bool Seen(const std::string& frame_id) const;
  void Remember(const std::string& frame_id);

  std::unique_ptr<std::istream> in_;
  Format format_;
  std::string source_;
  int line_no_ = 0, frames_read_ = 0;
  // CSV: the header's columns.
  int col_frame_ = -1, col_id_ = -1, col_u_ = -1, col_v_ = -1, col_time_ = -1;
  // JSON lines: whether the first frame gave a time (all or none must).
  std::optional<bool> json_times_;
  std::size_t num_cols_ = 0;
  // The record read ahead: the next frame's first.
  bool has_pending_ = false;
  Record pending_;
  // The current frame's ids, and every finished frame's id (its 64-bit
  // hash: 8 bytes a frame) to refuse a frame named again.
  std::unordered_set<int> ids_;
  std::vector<std::uint64_t> seen_sorted_;
  std::unordered_set<std::uint64_t> seen_recent_;
};

// Format by extension: .csv, or .jsonl / .ndjson / .json (JSON lines).
std::optional<std::vector<FrameObservation>> ReadObservationsFile(const std::string& path,
                                                                  std::string* error);
std::optional<std::vector<FrameObservation>> ParseObservationsCsv(
    const std::string& text, const std::string& source, std::string* error);
std::optional<std::vector<FrameObservation>> ParseObservationsJsonLines(
    const std::string& text, const std::string& source, std::string* error);

std::string ObservationsToCsv(const std::vector<FrameObservation>& frames);

}  // namespace dockbench::io

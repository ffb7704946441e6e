// The frames of a sequence report kept in a temporary file as a run makes
// them, so that a clip of any length costs the report a few numbers a frame
// of memory, not a record (issue 35: 10^5 frames and more through `pose
// --report`). Read back in order by FillSequenceReport.
#pragma once

#include <cstdio>
#include <functional>
#include <string>

#include "dockbench/lights/sequence_report.h"

namespace dockbench::lights {

class SequenceLog {
 public:
  SequenceLog() = default;
  ~SequenceLog();  // removes its file
  SequenceLog(const SequenceLog&) = delete;
  SequenceLog& operator=(const SequenceLog&) = delete;

  // Makes the file in the temporary folder; false and *error when it cannot.
  bool Open(std::string* error);
  // false when the write failed (a full disk): the report cannot be made.
  bool Add(const SequenceFrame& frame);
  int frames() const { return frames_; }
  // Every frame in order; false and *error when the file cannot be read back.
  bool ForEach(const std::function<void(const SequenceFrame&)>& visit,
               std::string* error) const;

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  int frames_ = 0;
  bool failed_ = false;
};

}  // namespace dockbench::lights

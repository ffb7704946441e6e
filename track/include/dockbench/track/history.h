// A tracker's records (tracker.h's TrackRecord) kept in a temporary file
// rather than in memory, for the offline smoother (smoother.h) of a
// recording of any length: about 4.9 kB a frame on disk, none in memory.
#pragma once

#include <cstddef>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "dockbench/track/tracker.h"

namespace dockbench::track {

class TrackHistory {
 public:
  // An anonymous temporary file (std::tmpfile: removed when closed); nullopt
  // and *error when none can be made.
  static std::optional<TrackHistory> Open(std::string* error);
  // False when the file cannot be written (a full disk).
  bool Add(const TrackRecord& record);
  // Record k (from 0, k < size()); false when the file cannot be read back.
  bool Get(std::size_t k, TrackRecord* record) const;
  std::size_t size() const { return size_; }

 private:
  struct Close {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  explicit TrackHistory(std::FILE* file) : file_(file) {}
  std::unique_ptr<std::FILE, Close> file_;
  std::size_t size_ = 0;
};

}  // namespace dockbench::track

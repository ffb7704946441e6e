// A tracker's records (tracker.h's TrackRecord) kept in a temporary file
// rather than in memory, for the offline smoother (smoother.h) of a
// recording of any length: about 5 kB a frame on disk (11 kB with
// Singer's model's 18 states), none in memory.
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
  // An anonymous temporary file (std::tmpfile: removed when closed) for
  // records of states of state_size (12 or 18: StateSize); nullopt and
  // *error when none can be made.
  static std::optional<TrackHistory> Open(int state_size, std::string* error);
  // False when the file cannot be written (a full disk).
  bool Add(const TrackRecord& record);
  // Record k (from 0, k < size()); false when the file cannot be read back.
  bool Get(std::size_t k, TrackRecord* record) const;
  std::size_t size() const { return size_; }
  int state_size() const { return n_; }

 private:
  struct Close {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  TrackHistory(std::FILE* file, int state_size) : file_(file), n_(state_size) {}
  std::size_t RecordDoubles() const;
  std::unique_ptr<std::FILE, Close> file_;
  int n_ = 12;
  std::size_t size_ = 0;
};

}  // namespace dockbench::track

// The offline smoother of a recorded track: Rauch-Tung-Striebel on the
// tracker's error state, each segment (a start to its loss) on its own, so
// that every frame's pose and covariance come from all the frames of its
// segment, not only the earlier ones.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dockbench/track/history.h"
#include "dockbench/track/tracker.h"

namespace dockbench::track {

// One entry per record (Tracker::history()): the smoothed state, or nullopt
// for a skipped record.
std::vector<std::optional<TrackState>> Smooth(const std::vector<TrackRecord>& records);

// The same over a history in a file, a record's smoothed state at a time
// (another temporary file holds them between the backward pass and the
// forward one): `visit` gets record k's, in order; false and *error when a
// file cannot be written or read back.
using SmoothedVisit =
    std::function<void(std::size_t k, const std::optional<TrackState>&)>;
bool SmoothHistory(const TrackHistory& history, const SmoothedVisit& visit,
                   std::string* error);

}  // namespace dockbench::track

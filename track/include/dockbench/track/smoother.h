// The offline smoother of a recorded track: Rauch-Tung-Striebel on the
// tracker's error state, each segment (a start to its loss) on its own, so
// that every frame's pose and covariance come from all the frames of its
// segment, not only the earlier ones.
#pragma once

#include <optional>
#include <vector>

#include "dockbench/track/tracker.h"

namespace dockbench::track {

// One entry per record (Tracker::history()): the smoothed state, or nullopt
// for a skipped record.
std::vector<std::optional<TrackState>> Smooth(const std::vector<TrackRecord>& records);

}  // namespace dockbench::track

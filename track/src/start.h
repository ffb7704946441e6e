// A track's first state: a loose prior around a start pose, updated by the
// frame's lights (the tracker's start, and each start hypothesis's).
#pragma once

#include "association.h"
#include "dockbench/track/tracker.h"
#include "light_update.h"

namespace dockbench::track::internal {

struct StartResult {
  TrackState prior;
  Association association;
  UpdateResult update;  // update.ok false: the lights gave no state
};

// by_ids: the frame's blob ids name the lights; otherwise the pose's
// prediction does, nearest pairs first.
StartResult StartAt(const CameraModel& camera, const Layout& layout,
                    const TrackerOptions& options, const TrackFrame& frame,
                    const Rigid3d& pose, bool by_ids);

// The 2-dof gate (options.gate_probability) and the chi-square quantile
// ChiSquareAt(dof, p) it comes from.
double ChiSquareAt(int dof, double p);

}  // namespace dockbench::track::internal

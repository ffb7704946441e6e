// The attitude prior as a last check on a frame's answer: the pose's pitch
// and roll against what the vehicle says of the station.
//
// Why: in the assignment search the prior is a cost, so an assignment far
// from it still wins when it is the only one the pixels' gate passes. On
// the pool footage with a layout fitted from it and 5 mm (whose lights 4
// and 5, seen in few frames, are off where clip 6401 sees them), the right
// assignment failed the gate and the 4-fold ring's relabelings at 90-180
// deg of roll were given as `ok` (20 of 30 frames of 6401). A gate on the
// prior inside the search moves that failure instead: for a station truly
// turned past the prior, its relabelings inside the prior would then win
// over its right assignment, whose light cues they contradict. Checked on
// the answer, either is no pose.
#pragma once

#include "dockbench/lights/match.h"

namespace dockbench::lights::internal {

// With options.attitude_prior, a match with a pose whose pitch and roll are
// beyond the prior's gate (chi-square, 2 dof, at options.gate_sigmas: 3.7
// sigma along one axis) becomes kNoConsistentAssignment, no pose, with a
// message naming the angles; otherwise nothing changes.
void RefuseBeyondAttitudePrior(const MatchOptions& options, MatchResult* match);

}  // namespace dockbench::lights::internal

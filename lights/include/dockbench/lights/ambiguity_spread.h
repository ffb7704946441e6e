// How far apart an ambiguous result's alternatives put the station. A
// vehicle steers by where the station is and which way its axis points;
// alternatives that agree on both (the relabelings of a symmetric ring
// turn the station about its own axis) leave it a pose to act on. Ones that
// put the station metres apart, or its axis tens of degrees apart (the pool
// footage's 4-5-light frames of a 4-fold ring), do not: whichever is
// reported, the vehicle would steer by a guess (docs/lights.md, "Ambiguous
// is not always a pose").
#pragma once

#include "dockbench/lights/match.h"
#include "dockbench/pose/layout.h"

namespace dockbench::lights {

struct AlternativesSpread {
  // The largest over the alternatives, against the best: the distance
  // between the layout's centroids in the camera frame, that distance over
  // the best's range to it, and the angle between the station's z axes.
  double offset_mm = 0.0;
  double offset_fraction = 0.0;
  double axis_deg = 0.0;
};

AlternativesSpread SpreadOfAlternatives(const Layout& layout, const MatchResult& match);

// An ambiguous match whose alternatives lie further apart than
// max_offset_fraction of the range or max_axis_deg becomes kUndecided (no
// pose) with a message saying how far. A negative limit turns its test off.
void RefuseUndecided(const Layout& layout, double max_offset_fraction,
                     double max_axis_deg, MatchResult* match);

}  // namespace dockbench::lights

#include "dockbench/lights/ambiguity_spread.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace dockbench::lights {

AlternativesSpread SpreadOfAlternatives(const Layout& layout, const MatchResult& match) {
  AlternativesSpread spread;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Landmark& l : layout.landmarks) centroid += l.position_in_station_mm;
  if (!layout.landmarks.empty()) centroid /= static_cast<double>(layout.landmarks.size());
  const Rigid3d& best = match.best.cam_from_station;
  const Eigen::Vector3d at = best * centroid;
  const Eigen::Vector3d axis = best.rotation.col(2);
  const double range = at.norm();
  for (const LightAssignment& a : match.alternatives) {
    const Rigid3d& other = a.cam_from_station;
    const double offset = (other * centroid - at).norm();
    const double cosine = std::clamp(axis.dot(other.rotation.col(2)), -1.0, 1.0);
    spread.offset_mm = std::max(spread.offset_mm, offset);
    spread.axis_deg = std::max(spread.axis_deg, std::acos(cosine) * 180.0 / M_PI);
  }
  spread.offset_fraction = range > 0.0 ? spread.offset_mm / range : 0.0;
  return spread;
}

void RefuseUndecided(const Layout& layout, double max_offset_fraction,
                     double max_axis_deg, MatchResult* match) {
  if (match->status != MatchStatus::kAmbiguous || match->alternatives.empty()) return;
  const AlternativesSpread s = SpreadOfAlternatives(layout, *match);
  const bool apart =
      (max_offset_fraction >= 0.0 && s.offset_fraction > max_offset_fraction) ||
      (max_axis_deg >= 0.0 && s.axis_deg > max_axis_deg);
  if (!apart) return;
  char why[256];
  std::snprintf(
      why, sizeof why,
      "%zu alternative assignment(s) put the station up to %.0f mm (%.0f %% of its "
      "range) and its axis %.1f deg from the best: undecided, no pose to steer by",
      match->alternatives.size(), s.offset_mm, 100.0 * s.offset_fraction, s.axis_deg);
  match->message = why;
  match->status = MatchStatus::kUndecided;
}

}  // namespace dockbench::lights

// Where a design's lights may go: the spec's rim or annulus, raised mount and
// keep-out discs, sampled densely enough to place lights at random (the
// search's starts) and to tell, before any work, whether the requested
// number fits at the requested spacing.
#pragma once

#include <Eigen/Core>
#include <random>
#include <vector>

#include "dockbench/layout/design_spec.h"

namespace dockbench::layout::internal {

class PlacementSampler {
 public:
  explicit PlacementSampler(const DesignSpec& spec);
  bool empty() const { return allowed_.empty(); }
  // n positions (station frame, mm) drawn from the allowed ones, each at
  // least min_spacing_mm from the others; false when 20 throws of darts fail.
  bool Place(int n, std::mt19937_64* rng, std::vector<Eigen::Vector3d>* out) const;
  // The most of n lights the darts placed in those throws.
  int MostPlaced(int n, std::mt19937_64* rng) const;

 private:
  int Throw(int n, std::mt19937_64* rng, std::vector<Eigen::Vector3d>* out) const;
  const DesignSpec& spec_;
  std::vector<Eigen::Vector2d> allowed_;  // x, y in the ring plane
};

// How far a position is outside what the spec allows (mm, 0 inside): the
// distance off the radius range plus the depth inside any keep-out disc; a
// height outside [0, max_height] is the parameters' bounds' to prevent.
double PlacementViolationMm(const DesignSpec& spec, const Eigen::Vector3d& p_mm);

// Over a layout: each light's violation, heights outside [-max_height, 0]
// and spacing deficits, summed (mm).
double LayoutPlacementViolationMm(const DesignSpec& spec, const Layout& layout);

// A tenth of a millimetre per light and pair is rounding, not a violation.
constexpr double kPlacementToleranceMm = 0.5;

}  // namespace dockbench::layout::internal

// RPnP: closed-form Perspective-n-Point (Li, Xu and Xie, "A Robust O(n)
// Solution to the Perspective-n-Point Problem", IEEE TPAMI 34(7), 2012),
// following docs/rpnp.md step by step.
//
// Solves  lambda_i * (m_i, 1) = R_cam_station * P_i + t_cam_station,  lambda_i > 0,
// for n >= 4 station points P_i (mm, planar or not) and their normalized
// image points m_i (pixels already passed through the inverse camera model).
// Returns every local minimum of the least-squares cost as a candidate, best
// (smallest mean reprojection error) first, and a status. Degenerate input
// (n < 4, coincident or collinear points, all bearings nearly equal,
// non-finite values) gets a status, never a NaN pose.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dockbench/pose/rigid3.h"
#include "dockbench/pose/status.h"

namespace dockbench {

struct RpnpOptions {
  // Force the rotation-axis pair (i1, i2), indices into the input, so results
  // can be compared case by case with another implementation.
  std::optional<std::pair<int, int>> forced_axis_pair;
  // Up to this many points every pair is tried for the widest bearing angle;
  // above it a deterministic O(n) search is used (the bearing farthest from
  // the mean bearing, then the bearing farthest from that one).
  int exhaustive_pair_search_max_n = 32;
  // The widest angle between two bearings must exceed this, or the points
  // project to (almost) one pixel and the pose is not determined.
  double min_bearing_spread_rad = 1e-4;
  // Two station points closer than this fraction of the point-set extent are
  // coincident; a point set whose second principal extent is below this
  // fraction of the first is collinear.
  double degeneracy_tolerance = 1e-9;

  bool Validate(std::string* error) const;
};

struct RpnpCandidate {
  Rigid3d cam_from_station;
  // Mean over points of |projection - m_i| in normalized image units.
  double mean_reprojection_error = 0.0;
  // The minimum x of the cost H(x) this candidate came from (docs/rpnp.md).
  double root_x = 0.0;
};

struct RpnpResult {
  PoseStatus status = PoseStatus::kNoSolution;
  std::string message;
  std::vector<RpnpCandidate> candidates;  // best first; empty unless status is kOk
  int axis_i1 = -1;
  int axis_i2 = -1;
  bool ok() const { return status == PoseStatus::kOk; }
};

RpnpResult SolveRpnp(const std::vector<Eigen::Vector3d>& points_in_station_mm,
                     const std::vector<Eigen::Vector2d>& normalized_points,
                     const RpnpOptions& options = {});

namespace rpnp_internal {
// Quartic h(x) = a x^4 + b x^3 + c x^2 + d x + e of docs/rpnp.md step 3,
// coefficients {a, b, c, d, e}.
std::array<double, 5> QuarticCoefficients(double c1, double c2, double c3, double s1,
                                          double s2, double D1, double D2, double D3);
}  // namespace rpnp_internal

}  // namespace dockbench

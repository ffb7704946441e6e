// The pose pipeline for one frame of landmark pixels:
//   undistort -> RPnP candidates (+ the mirrored planar minimum of each)
//   -> refine each (refine.h) -> distinct candidates sorted by cost
//   -> covariance of the best (covariance.h) and the ambiguity ratio.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dockbench/pose/camera.h"
#include "dockbench/pose/candidate.h"
#include "dockbench/pose/covariance.h"
#include "dockbench/pose/refine.h"
#include "dockbench/pose/rigid3.h"
#include "dockbench/pose/rpnp.h"
#include "dockbench/pose/status.h"

namespace dockbench {

// The smallest pixel sigma a caller may state: below it (1e-300) the
// chi-square of any residual overflows to infinity.
constexpr double kMinPixelSigmaPx = 1e-6;

struct PoseEstimatorOptions {
  RpnpOptions rpnp;
  bool refine = true;
  RefineOptions refine_options;
  // For a planar layout, also refine the mirror image of the best refined
  // candidate about the line of sight (the other minimum of the planar
  // ambiguity), which RPnP alone often misses at range. Without refinement
  // the mirror of each RPnP candidate is added instead.
  bool add_planar_flip_candidates = true;
  // Sigma of the pixel noise for the covariance; 0 estimates it from the
  // residuals of the best candidate; else in [kMinPixelSigmaPx, 1000].
  double pixel_sigma_px = 0.0;
  // The covariance of the best candidate costs about as much as one
  // refinement; callers that only need the pose can skip it.
  bool compute_covariance = true;
  // Status kInconsistentFit instead of kOk when the best candidate's
  // chi-square, 2 cost / sigma^2 (sigma: pixel_sigma_px, or
  // consistency_sigma_px when that is 0), exceeds the chi-square quantile
  // of 2N - 6 degrees of freedom (+2 with an attitude prior) at this many
  // normal sigmas: 3.09 rejects 0.1 % of consistent fits. Eight random
  // pixels fitted at 307 px RMS were "ok" without it. Only refined poses are
  // tested (the test assumes a least-squares fit). 0 turns the gate off
  // (callers that only want a starting pose, or that gate themselves).
  double consistency_gate_sigmas = 3.09;
  double consistency_sigma_px = 2.0;

  bool Validate(std::string* error) const;
};

struct PoseEstimate {
  PoseStatus status = PoseStatus::kNoSolution;
  std::string message;
  std::vector<PoseCandidateResult> candidates;  // distinct, lowest cost first
  PoseCovariance covariance;                    // of candidates[0]
  // cost(second) / cost(best): near 1 means the planar ambiguity is not
  // resolved by the data. +inf when there is one candidate or the best cost is 0.
  double second_to_best_cost_ratio = 0.0;
  int rpnp_axis_i1 = -1, rpnp_axis_i2 = -1;

  bool ok() const { return status == PoseStatus::kOk; }
  const PoseCandidateResult& best() const { return candidates.front(); }
};

PoseEstimate EstimatePose(const CameraModel& camera,
                          const std::vector<Eigen::Vector3d>& points_in_station_mm,
                          const std::vector<Eigen::Vector2d>& pixels,
                          const PoseEstimatorOptions& options = {});

// The other minimum of the planar ambiguity next to `pose`: the station
// plane's normal reflected about the line of sight to the plane's centroid,
// the centroid kept in place.
Rigid3d MirrorAboutLineOfSight(const Rigid3d& cam_from_station,
                               const Eigen::Vector3d& plane_centroid_in_station_mm,
                               const Eigen::Vector3d& plane_normal_in_station);

}  // namespace dockbench

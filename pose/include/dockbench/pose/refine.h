// Pose refinement: reprojection least squares in pixels through the full
// camera model (distortion included), solved with Ceres.
//
// Parameters: a rotation increment delta (angle-axis, radians, applied on the
// left in the camera frame, R = Exp(delta) R0 with R0 the start rotation, so
// the rotation stays on SO(3)) and t_cam_station (scaled internally by the
// start range so both blocks are of order one). Levenberg-Marquardt.
//
// Without a robust loss the solve uses ceres::TinySolver (dense, no
// allocation per iteration: a per-call ceres::Problem set-up would cost more
// than the solve at n = 8); with a Huber or Cauchy loss it uses a
// ceres::Problem with one residual block per point and the loss on each.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "dockbench/pose/camera.h"
#include "dockbench/pose/rigid3.h"
#include "dockbench/pose/termination.h"

namespace dockbench {

enum class RobustLoss { kNone, kHuber, kCauchy };
// "none", "huber", "cauchy"; ParseRobustLoss returns nullopt for anything else.
const char* RobustLossName(RobustLoss loss);
std::optional<RobustLoss> ParseRobustLoss(const std::string& name);

// A prior on the station's pitch and roll relative to the camera (yaw, pitch,
// roll of docs/frames.md), as a vehicle's IMU and the station's known attitude
// give them. It chooses between the two planar minima at range.
struct AttitudePrior {
  double pitch_deg = 0.0;
  double roll_deg = 0.0;
  double sigma_deg = 1.0;
};

// Passes of max_iterations each: a pass that ends at its cap and still
// lowers the cost is followed by another, up to this many (max_passes).
constexpr int kMaxRefinePasses = 8;

struct RefineOptions {
  RobustLoss loss = RobustLoss::kNone;
  double loss_scale_px = 2.0;
  int max_iterations = 50;
  std::optional<AttitudePrior> attitude_prior;
  // Pixel noise sigma that weighs the prior against the reprojection terms:
  // prior residual = pixel_sigma_px * (angle - prior) / sigma_deg, so the
  // whole cost stays in px^2.
  double prior_pixel_sigma_px = 1.0;
  int max_passes = kMaxRefinePasses;
  // Screening (0: off): a pass also stops once a step lowers the cost by less
  // than this fraction of the pass's starting cost. A wrong correspondence
  // leaves large residuals, from which Gauss-Newton converges only linearly:
  // to the tolerances of solver_tolerances.h that is 20-50 iterations spent
  // on a hypothesis the gate rejects anyway. The cost is then good to about
  // this fraction, the pose is not (a planar pose's flat valley); refine an
  // answer again without it (the light matcher's search does:
  // solver_tolerances.h, kHypothesisScreening).
  double screening_relative_cost = 0.0;

  bool Validate(std::string* error) const;
};

struct RefineResult {
  bool usable = false;  // finite, every point in front of the camera
  Termination termination = Termination::kNotRun;
  std::string termination_message;  // the solver's words, or why it did not run
  int iterations = 0;
  Rigid3d cam_from_station;
  // 1/2 sum of squared residuals (reprojection in px, plus the prior), with the
  // robust loss applied when one is set.
  double cost = 0.0;
  double rms_px = 0.0;  // RMS of the reprojection residual norms, no loss applied
  std::vector<Eigen::Vector2d> residuals_px;  // projection - observed
};

// weights (empty: all 1; else one per point, positive and finite) multiply
// each point's residual: a typical sigma over the point's own, so that a
// point known less well (a light cut by the image's edge) pulls the pose
// less, and the cost stays in px^2 of a typical point, as the attitude
// prior's prior_pixel_sigma_px assumes. residuals_px and rms_px stay
// unweighted; cost is weighted. A bad weights vector is an unusable result.
RefineResult RefinePose(const CameraModel& camera,
                        const std::vector<Eigen::Vector3d>& points_in_station_mm,
                        const std::vector<Eigen::Vector2d>& pixels,
                        const Rigid3d& initial_cam_from_station,
                        const RefineOptions& options,
                        const std::vector<double>& weights = {});

// Residuals and cost of a pose without optimising (loss, prior and weights
// as above).
RefineResult EvaluatePose(const CameraModel& camera,
                          const std::vector<Eigen::Vector3d>& points_in_station_mm,
                          const std::vector<Eigen::Vector2d>& pixels,
                          const Rigid3d& cam_from_station, const RefineOptions& options,
                          const std::vector<double>& weights = {});

}  // namespace dockbench

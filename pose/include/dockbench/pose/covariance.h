// Pose covariance and the Cramer-Rao bound, from the reprojection Jacobian.
//
// Parameter order of every 6x6 matrix here:
//   [0..2] rotation tangent delta (radians): R = Exp(delta) * R_cam_station,
//          a left increment, i.e. about the camera frame axes;
//   [3..5] t_cam_station (mm): the station origin in the camera frame.
// For Gaussian pixel noise of sigma px on each coordinate, the covariance of
// an efficient estimator is sigma^2 (J^T J)^-1 with J the 2n x 6 Jacobian of
// the projected pixels; at the true pose that is the Cramer-Rao bound.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dockbench/pose/camera.h"
#include "dockbench/pose/refine.h"
#include "dockbench/pose/rigid3.h"

namespace dockbench {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// 2n x 6 Jacobian of the pixels w.r.t. (delta, t_cam_station_mm). Returns
// false when a point is behind the camera or the result is not finite.
bool ReprojectionJacobian(const CameraModel& camera,
                          const std::vector<Eigen::Vector3d>& points_in_station_mm,
                          const Rigid3d& cam_from_station, Eigen::MatrixXd* jacobian);

struct PoseCovariance {
  bool valid = false;
  std::string message;  // why not valid (rank deficient, too few points, ...)
  // The information matrix is full rank, but barely: a 1-sigma rotation
  // above kMaxObservableRotationRad or a 1-sigma position beyond the range
  // (lights 1 mm off a line gave bounds of 1e7 degrees). Not valid then.
  bool unobservable = false;
  Matrix6d covariance = Matrix6d::Zero();  // order above
  // The sigma it was scaled with; of a weighted covariance, the points' RMS.
  double pixel_sigma_px = 0.0;
  // 1-sigma of the derived quantities.
  double yaw_sigma_deg = 0.0, pitch_sigma_deg = 0.0, roll_sigma_deg = 0.0;
  Eigen::Vector3d position_sigma_mm =
      Eigen::Vector3d::Zero();  // x, y, z of t_cam_station
  // sqrt(trace) of the rotation block (rad) and of the translation block (mm):
  // the predicted RMS of the geodesic rotation error and of the position error.
  double rotation_rms_rad = 0.0;
  double position_rms_mm = 0.0;
};

constexpr double kMaxObservableRotationRad = 1.0;  // 57 deg

// Covariance at `cam_from_station`. pixel_sigma_px > 0 scales it directly;
// pixel_sigma_px == 0 estimates sigma from the residuals
// (sqrt(sum r^2 / (2n - 6)), needs n > 3). An attitude prior adds its
// information (weighted as in RefineOptions). layout_sigma_mm > 0: the
// points are known to that (1-sigma per axis and point, independent): the
// error their offsets move the estimate by is added, info^-1 J^T (G
// layout_sigma^2 G^T) J info^-1 with G the pixels' Jacobian in the points
// (the noise's own sigma estimated from residuals would hold some of it
// twice: give pixel_sigma_px with it).
PoseCovariance ComputePoseCovariance(
    const CameraModel& camera, const std::vector<Eigen::Vector3d>& points_in_station_mm,
    const std::vector<Eigen::Vector2d>& pixels, const Rigid3d& cam_from_station,
    double pixel_sigma_px, const RefineOptions& refine_options = {},
    double layout_sigma_mm = 0.0);

// The covariance of a weighted refinement (RefinePose with weights; empty:
// all 1) whose points carry each its own pixel noise sigma (px per
// coordinate): a light known to 0.1 px and one a rim cut to 2 px are each
// weighed by what they are worth, where one sigma for all (above) states
// the pose by their RMS. With the attitude prior of refine_options, whose
// residual is in px at prior_pixel_sigma_px, and the layout's error as
// above.
PoseCovariance ComputeWeightedPoseCovariance(
    const CameraModel& camera, const std::vector<Eigen::Vector3d>& points_in_station_mm,
    const Rigid3d& cam_from_station, const std::vector<double>& point_sigmas_px,
    const std::vector<double>& weights, const RefineOptions& refine_options = {},
    double layout_sigma_mm = 0.0);

// The Cramer-Rao bound at the true pose for pixel noise sigma (no prior).
PoseCovariance CramerRaoBound(const CameraModel& camera,
                              const std::vector<Eigen::Vector3d>& points_in_station_mm,
                              const Rigid3d& true_cam_from_station,
                              double pixel_sigma_px);

}  // namespace dockbench

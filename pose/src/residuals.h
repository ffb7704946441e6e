// Cost functors shared by the refinement and the covariance (private).
#pragma once

#include <ceres/rotation.h>

#include <Eigen/Core>
#include <cmath>

#include "dockbench/pose/camera.h"
#include "dockbench/pose/euler.h"
#include "dockbench/pose/refine.h"

namespace dockbench::internal {

// Pixel residual of one point. Parameters (6): delta (rad, left increment of
// the rotation in the camera frame) then t_cam_station / translation_scale_mm.
struct PointResidual {
  const CameraModel* camera;
  Eigen::Vector3d rotated_point;  // R0 * P, camera-frame orientation, mm
  Eigen::Vector2d observed_px;
  double translation_scale_mm;
  // The residual's weight (RefinePose's weights): 1, or a typical sigma over
  // this point's.
  double weight = 1.0;

  // Residual given when a point falls behind the camera: large and flat, so
  // any step that gets there is rejected by the trust region.
  static constexpr double kBehindCameraResidualPx = 1e6;

  template <typename T>
  bool operator()(const T* params, T* residual) const {
    const T p[3] = {T(rotated_point.x()), T(rotated_point.y()), T(rotated_point.z())};
    T x[3];
    ceres::AngleAxisRotatePoint(params, p, x);
    for (int i = 0; i < 3; ++i) x[i] += params[3 + i] * translation_scale_mm;
    return FromCameraPoint(x, residual);
  }

  // Same residual with the increment already turned into a row-major rotation
  // matrix Rd: the stacked solver builds Rd once for all points.
  template <typename T>
  bool WithRotation(const T* Rd, const T* params, T* residual) const {
    T x[3];
    for (int r = 0; r < 3; ++r)
      x[r] = Rd[3 * r] * rotated_point.x() + Rd[3 * r + 1] * rotated_point.y() +
             Rd[3 * r + 2] * rotated_point.z() + params[3 + r] * translation_scale_mm;
    return FromCameraPoint(x, residual);
  }

  template <typename T>
  bool FromCameraPoint(const T* x, T* residual) const {
    T pixel[2];
    if (!ProjectPoint(*camera, x, pixel)) {
      residual[0] = T(kBehindCameraResidualPx);
      residual[1] = T(kBehindCameraResidualPx);
      return true;
    }
    residual[0] = (pixel[0] - observed_px.x()) * weight;
    residual[1] = (pixel[1] - observed_px.y()) * weight;
    return true;
  }
};

// Attitude prior on pitch and roll of R = Exp(delta) R0; residuals in px
// (weight = pixel_sigma / prior_sigma, angles in radians).
struct AttitudePriorResidual {
  Eigen::Matrix3d R0;
  double pitch_rad, roll_rad, weight_px_per_rad;

  template <typename T>
  bool operator()(const T* params, T* residual) const {
    T Rd[9];
    ceres::AngleAxisToRotationMatrix(params, ceres::RowMajorAdapter3x3(Rd));
    T R[9];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        R[3 * r + c] =
            Rd[3 * r] * R0(0, c) + Rd[3 * r + 1] * R0(1, c) + Rd[3 * r + 2] * R0(2, c);
    T yaw, pitch, roll;
    YawPitchRollRadFromRotation(R, &yaw, &pitch, &roll);
    T droll = roll - roll_rad;
    // Wrap the roll difference into (-pi, pi].
    if (droll > T(M_PI)) droll -= T(2.0 * M_PI);
    if (droll < T(-M_PI)) droll += T(2.0 * M_PI);
    residual[0] = (pitch - pitch_rad) * weight_px_per_rad;
    residual[1] = droll * weight_px_per_rad;
    return true;
  }
};

// The prior of options.attitude_prior (which must be set) about the chart
// centred at R0, weighted as RefineOptions documents.
inline AttitudePriorResidual MakeAttitudePrior(const Eigen::Matrix3d& R0,
                                               const RefineOptions& options) {
  const auto& a = *options.attitude_prior;
  constexpr double kRadPerDeg = M_PI / 180.0;
  return AttitudePriorResidual{R0, a.pitch_deg * kRadPerDeg, a.roll_deg * kRadPerDeg,
                               options.prior_pixel_sigma_px / (a.sigma_deg * kRadPerDeg)};
}

}  // namespace dockbench::internal

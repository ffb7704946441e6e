#include "dockbench/pose/covariance.h"

#include <ceres/jet.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>

#include "residuals.h"

namespace dockbench {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;
using Jet6 = ceres::Jet<double, 6>;

Eigen::Matrix<double, 2, 6> PriorJacobian(const Rigid3d& pose,
                                          const RefineOptions& options) {
  // Only the Jacobian is used, so the prior's own values do not matter.
  const internal::AttitudePriorResidual prior =
      internal::MakeAttitudePrior(pose.rotation, options);
  Jet6 params[6];
  for (int i = 0; i < 6; ++i) params[i] = Jet6(0.0, i);
  Jet6 res[2];
  prior(params, res);
  Eigen::Matrix<double, 2, 6> J;
  J.row(0) = res[0].v.transpose();
  J.row(1) = res[1].v.transpose();
  return J;
}

}  // namespace

bool ReprojectionJacobian(const CameraModel& camera,
                          const std::vector<Eigen::Vector3d>& P, const Rigid3d& pose,
                          Eigen::MatrixXd* jacobian) {
  jacobian->resize(2 * static_cast<Eigen::Index>(P.size()), 6);
  Jet6 params[6];
  for (int i = 0; i < 3; ++i) params[i] = Jet6(0.0, i);
  // Translation block in mm: scale 1.
  for (int i = 0; i < 3; ++i) params[3 + i] = Jet6(pose.translation[i], 3 + i);
  for (std::size_t k = 0; k < P.size(); ++k) {
    const Eigen::Vector3d Xc = pose * P[k];
    if (!(Xc.z() > 0.0)) return false;
    internal::PointResidual r{&camera, pose.rotation * P[k], Eigen::Vector2d::Zero(),
                              1.0};
    Jet6 res[2];
    r(params, res);
    jacobian->row(2 * k) = res[0].v.transpose();
    jacobian->row(2 * k + 1) = res[1].v.transpose();
  }
  return jacobian->allFinite();
}

PoseCovariance ComputePoseCovariance(const CameraModel& camera,
                                     const std::vector<Eigen::Vector3d>& P,
                                     const std::vector<Eigen::Vector2d>& pixels,
                                     const Rigid3d& pose, double pixel_sigma_px,
                                     const RefineOptions& refine_options,
                                     double layout_sigma_mm) {
  PoseCovariance out;
  const int n = static_cast<int>(P.size());
  if (n < 3) {
    out.message = "too few points for a covariance";
    return out;
  }
  Eigen::MatrixXd J;
  if (!ReprojectionJacobian(camera, P, pose, &J)) {
    out.message = "Jacobian not available (point behind the camera or non-finite)";
    return out;
  }
  double sigma = pixel_sigma_px;
  if (!(sigma > 0.0)) {
    if (pixels.size() != P.size() || 2 * n <= 6) {
      out.message = "sigma from residuals needs more than 3 points with pixels";
      return out;
    }
    double sum_sq = 0.0;
    for (int k = 0; k < n; ++k) {
      const auto px = Project(camera, pose * P[k]);
      sum_sq += (*px - pixels[k]).squaredNorm();
    }
    sigma = std::sqrt(sum_sq / (2.0 * n - 6.0));
    if (!(sigma > 0.0)) {
      out.message = "residuals are zero: give a pixel sigma to scale the covariance";
      return out;
    }
  }
  Matrix6d info = J.transpose() * J;
  if (refine_options.attitude_prior) {
    const Eigen::Matrix<double, 2, 6> Jp = PriorJacobian(pose, refine_options);
    // The prior residual is in px at prior_pixel_sigma_px; rescale to sigma.
    const double w = sigma / refine_options.prior_pixel_sigma_px;
    info += w * w * Jp.transpose() * Jp;
  }
  // Rank check on the scale-normalised information matrix.
  const Eigen::VectorXd d = info.diagonal().cwiseSqrt().cwiseInverse();
  if (!d.allFinite()) {
    out.message = "information matrix has a zero diagonal (rank deficient)";
    return out;
  }
  const Matrix6d normalized = d.asDiagonal() * info * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(normalized);
  if (!(eig.eigenvalues()(0) > 1e-12 * eig.eigenvalues()(5))) {
    out.message = "information matrix is rank deficient";
    return out;
  }
  const Matrix6d normalized_inv = eig.eigenvectors() *
                                  eig.eigenvalues().cwiseInverse().asDiagonal() *
                                  eig.eigenvectors().transpose();
  const Matrix6d info_inv = d.asDiagonal() * normalized_inv * d.asDiagonal();
  out.covariance = sigma * sigma * info_inv;
  if (layout_sigma_mm > 0.0) {
    // A point's offset moves its pixel as t_cam_station does, turned into
    // the station: G_k = J_k(:, 3..5) R. The estimate moves by
    // info^-1 J^T G offset; offsets independent per point and axis.
    Matrix6d moved = Matrix6d::Zero();
    for (int k = 0; k < n; ++k) {
      const Eigen::Matrix<double, 2, 3> G = J.block<2, 3>(2 * k, 3) * pose.rotation;
      const Eigen::Matrix<double, 6, 3> A =
          info_inv * J.block<2, 6>(2 * k, 0).transpose() * G;
      moved += A * A.transpose();
    }
    out.covariance += layout_sigma_mm * layout_sigma_mm * moved;
  }
  out.pixel_sigma_px = sigma;
  out.valid = out.covariance.allFinite();
  if (!out.valid) {
    out.message = "covariance is not finite";
    return out;
  }
  // Euler-angle sigmas through the Jacobian of yaw/pitch/roll w.r.t. delta.
  ceres::Jet<double, 3> delta[3] = {ceres::Jet<double, 3>(0.0, 0),
                                    ceres::Jet<double, 3>(0.0, 1),
                                    ceres::Jet<double, 3>(0.0, 2)};
  ceres::Jet<double, 3> Rd[9], R[9];
  ceres::AngleAxisToRotationMatrix(delta, ceres::RowMajorAdapter3x3(Rd));
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      R[3 * r + c] = Rd[3 * r] * pose.rotation(0, c) +
                     Rd[3 * r + 1] * pose.rotation(1, c) +
                     Rd[3 * r + 2] * pose.rotation(2, c);
  ceres::Jet<double, 3> yaw, pitch, roll;
  YawPitchRollRadFromRotation(R, &yaw, &pitch, &roll);
  Eigen::Matrix3d Je;
  Je.row(0) = yaw.v.transpose();
  Je.row(1) = pitch.v.transpose();
  Je.row(2) = roll.v.transpose();
  const Eigen::Matrix3d cov_euler =
      Je * out.covariance.topLeftCorner<3, 3>() * Je.transpose();
  out.yaw_sigma_deg = std::sqrt(cov_euler(0, 0)) * kDegPerRad;
  out.pitch_sigma_deg = std::sqrt(cov_euler(1, 1)) * kDegPerRad;
  out.roll_sigma_deg = std::sqrt(cov_euler(2, 2)) * kDegPerRad;
  out.position_sigma_mm = out.covariance.bottomRightCorner<3, 3>().diagonal().cwiseSqrt();
  out.rotation_rms_rad = std::sqrt(out.covariance.topLeftCorner<3, 3>().trace());
  out.position_rms_mm = std::sqrt(out.covariance.bottomRightCorner<3, 3>().trace());
  if (!(out.rotation_rms_rad <= kMaxObservableRotationRad) ||
      !(out.position_rms_mm <= std::max(pose.translation.norm(), 1.0))) {
    char buf[200];
    std::snprintf(
        buf, sizeof(buf),
        "unobservable: 1-sigma rotation %.3g deg, position %.3g mm at a range of %.3g mm "
        "(near-degenerate geometry, e.g. lights nearly on a line)",
        out.rotation_rms_rad * kDegPerRad, out.position_rms_mm, pose.translation.norm());
    out.message = buf;
    out.valid = false;
    out.unobservable = true;
  }
  return out;
}

PoseCovariance CramerRaoBound(const CameraModel& camera,
                              const std::vector<Eigen::Vector3d>& P,
                              const Rigid3d& true_pose, double pixel_sigma_px) {
  if (!(pixel_sigma_px > 0.0)) {
    PoseCovariance out;
    out.message = "the Cramer-Rao bound needs a positive pixel sigma";
    return out;
  }
  return ComputePoseCovariance(camera, P, {}, true_pose, pixel_sigma_px);
}

}  // namespace dockbench

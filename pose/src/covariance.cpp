#include "dockbench/pose/covariance.h"

#include <ceres/jet.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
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

namespace {

// The inverse of an information matrix, rank-checked on its scale-normalised
// form (rotation in rad and position in mm differ by orders of magnitude).
bool InvertInformation(const Matrix6d& info, Matrix6d* inverse, std::string* message) {
  const Eigen::VectorXd d = info.diagonal().cwiseSqrt().cwiseInverse();
  if (!d.allFinite()) {
    *message = "information matrix has a zero diagonal (rank deficient)";
    return false;
  }
  const Matrix6d normalized = d.asDiagonal() * info * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(normalized);
  if (!(eig.eigenvalues()(0) > 1e-12 * eig.eigenvalues()(5))) {
    *message = "information matrix is rank deficient";
    return false;
  }
  const Matrix6d normalized_inv = eig.eigenvectors() *
                                  eig.eigenvalues().cwiseInverse().asDiagonal() *
                                  eig.eigenvectors().transpose();
  *inverse = d.asDiagonal() * normalized_inv * d.asDiagonal();
  return true;
}

// out->covariance's derived sigmas (Euler angles through the Jacobian of
// yaw/pitch/roll w.r.t. delta, RMS) and the observability test.
void Describe(const Rigid3d& pose, PoseCovariance* out) {
  out->valid = out->covariance.allFinite();
  if (!out->valid) {
    out->message = "covariance is not finite";
    return;
  }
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
      Je * out->covariance.topLeftCorner<3, 3>() * Je.transpose();
  out->yaw_sigma_deg = std::sqrt(cov_euler(0, 0)) * kDegPerRad;
  out->pitch_sigma_deg = std::sqrt(cov_euler(1, 1)) * kDegPerRad;
  out->roll_sigma_deg = std::sqrt(cov_euler(2, 2)) * kDegPerRad;
  out->position_sigma_mm =
      out->covariance.bottomRightCorner<3, 3>().diagonal().cwiseSqrt();
  out->rotation_rms_rad = std::sqrt(out->covariance.topLeftCorner<3, 3>().trace());
  out->position_rms_mm = std::sqrt(out->covariance.bottomRightCorner<3, 3>().trace());
  if (!(out->rotation_rms_rad <= kMaxObservableRotationRad) ||
      !(out->position_rms_mm <= std::max(pose.translation.norm(), 1.0))) {
    char buf[200];
    std::snprintf(
        buf, sizeof(buf),
        "unobservable: 1-sigma rotation %.3g deg, position %.3g mm at a range of %.3g mm "
        "(near-degenerate geometry, e.g. lights nearly on a line)",
        out->rotation_rms_rad * kDegPerRad, out->position_rms_mm,
        pose.translation.norm());
    out->message = buf;
    out->valid = false;
    out->unobservable = true;
  }
}

// What a point's offset in the station does to the estimate: its pixel moves
// as t_cam_station does, turned into the station, G_k = J_k(:, 3..5) R, and
// the estimate by gain_k G_k (gain_k: the estimate's change with point k's
// pixel); offsets independent per point and axis, of layout_sigma_mm each.
template <typename Gain>
Matrix6d LayoutShare(const Eigen::MatrixXd& J, const Rigid3d& pose, int n,
                     double layout_sigma_mm, const Gain& gain) {
  Matrix6d moved = Matrix6d::Zero();
  for (int k = 0; k < n; ++k) {
    const Eigen::Matrix<double, 2, 3> G = J.block<2, 3>(2 * k, 3) * pose.rotation;
    const Eigen::Matrix<double, 6, 3> A = gain(k) * G;
    moved += A * A.transpose();
  }
  return layout_sigma_mm * layout_sigma_mm * moved;
}

}  // namespace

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
  Matrix6d info_inv;
  if (!InvertInformation(info, &info_inv, &out.message)) return out;
  out.covariance = sigma * sigma * info_inv;
  if (layout_sigma_mm > 0.0)
    out.covariance += LayoutShare(J, pose, n, layout_sigma_mm, [&](int k) {
      return Eigen::Matrix<double, 6, 2>(info_inv * J.block<2, 6>(2 * k, 0).transpose());
    });
  out.pixel_sigma_px = sigma;
  Describe(pose, &out);
  return out;
}

PoseCovariance ComputeWeightedPoseCovariance(
    const CameraModel& camera, const std::vector<Eigen::Vector3d>& P, const Rigid3d& pose,
    const std::vector<double>& point_sigmas_px, const std::vector<double>& weights,
    const RefineOptions& refine_options, double layout_sigma_mm) {
  PoseCovariance out;
  const int n = static_cast<int>(P.size());
  if (n < 3) {
    out.message = "too few points for a covariance";
    return out;
  }
  const auto positive = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(),
                       [](double x) { return std::isfinite(x) && x > 0.0; });
  };
  if (point_sigmas_px.size() != P.size() || !positive(point_sigmas_px) ||
      (!weights.empty() && (weights.size() != P.size() || !positive(weights)))) {
    out.message = "a positive, finite sigma (and weight) per point is needed";
    return out;
  }
  Eigen::MatrixXd J;
  if (!ReprojectionJacobian(camera, P, pose, &J)) {
    out.message = "Jacobian not available (point behind the camera or non-finite)";
    return out;
  }
  // The refinement minimises sum_k w_k^2 |r_k|^2 (+ the prior's, in px at
  // prior_pixel_sigma_px): its Hessian H and, with each pixel's own noise
  // sigma_k, the noise its gradient carries, M; the estimate's covariance is
  // H^-1 M H^-1 (sigma_k^2 H^-1 where every w_k is 1 / sigma_k).
  Matrix6d H = Matrix6d::Zero(), M = Matrix6d::Zero();
  double sum_s2 = 0.0;
  for (int k = 0; k < n; ++k) {
    const double w2 = weights.empty() ? 1.0 : weights[k] * weights[k];
    const double s2 = point_sigmas_px[k] * point_sigmas_px[k];
    const Matrix6d JtJ = J.block<2, 6>(2 * k, 0).transpose() * J.block<2, 6>(2 * k, 0);
    H += w2 * JtJ;
    M += w2 * w2 * s2 * JtJ;
    sum_s2 += s2;
  }
  if (refine_options.attitude_prior) {
    const Eigen::Matrix<double, 2, 6> Jp = PriorJacobian(pose, refine_options);
    const double prior_s = refine_options.prior_pixel_sigma_px;
    H += Jp.transpose() * Jp;
    M += prior_s * prior_s * Jp.transpose() * Jp;
  }
  Matrix6d H_inv;
  if (!InvertInformation(H, &H_inv, &out.message)) return out;
  out.covariance = H_inv * M * H_inv;
  if (layout_sigma_mm > 0.0)
    out.covariance += LayoutShare(J, pose, n, layout_sigma_mm, [&](int k) {
      const double w2 = weights.empty() ? 1.0 : weights[k] * weights[k];
      return Eigen::Matrix<double, 6, 2>(w2 * H_inv *
                                         J.block<2, 6>(2 * k, 0).transpose());
    });
  out.covariance = 0.5 * (out.covariance + out.covariance.transpose());
  out.pixel_sigma_px = std::sqrt(sum_s2 / n);
  Describe(pose, &out);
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

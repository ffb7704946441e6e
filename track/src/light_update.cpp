#include "light_update.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "dockbench/pose/projection_jacobian.h"
#include "motion.h"

namespace dockbench::track::internal {
namespace {

// The stacked pixels and Jacobian of every light at x; false when one
// cannot be projected.
bool Linearise(const CameraModel& camera, const TrackState& x,
               const std::vector<LightMeasurement>& lights, Eigen::VectorXd* predicted,
               Eigen::MatrixXd* H) {
  const int m = static_cast<int>(lights.size());
  predicted->resize(2 * m);
  H->resize(2 * m, 12);
  for (int i = 0; i < m; ++i) {
    Eigen::Vector2d px;
    Matrix2x12d J;
    if (!PredictPixel(camera, x, lights[i].point_in_station_mm, &px, &J)) return false;
    predicted->segment<2>(2 * i) = px;
    H->block<2, 12>(2 * i, 0) = J;
  }
  return true;
}

}  // namespace

bool PredictPixel(const CameraModel& camera, const TrackState& x,
                  const Eigen::Vector3d& point, Eigen::Vector2d* pixel,
                  Matrix2x12d* jacobian) {
  const Eigen::Matrix3d Rt = x.R_station_cam.transpose();
  const Eigen::Vector3d in_cam = Rt * (point - x.p_station_cam_mm);
  Eigen::Matrix<double, 2, 3> d_pixel;
  if (!ProjectWithJacobian(camera, in_cam, pixel, &d_pixel)) return false;
  // in_cam = Exp(-dtheta) R^T (point - p - dp): d/d dtheta = [in_cam]x,
  // d/d dp = -R^T; the rates do not enter.
  jacobian->setZero();
  jacobian->block<2, 3>(0, 0) = d_pixel * Skew(in_cam);
  jacobian->block<2, 3>(0, 3) = -d_pixel * Rt;
  return pixel->allFinite() && jacobian->allFinite();
}

UpdateResult IteratedUpdate(const CameraModel& camera, const TrackState& prior,
                            const std::vector<LightMeasurement>& lights,
                            const TrackerOptions& options) {
  UpdateResult out;
  const int n = 2 * static_cast<int>(lights.size());
  Eigen::VectorXd z(n), r_diag(n);
  for (std::size_t i = 0; i < lights.size(); ++i) {
    z.segment<2>(2 * i) = lights[i].pixel_px;
    r_diag.segment<2>(2 * i).setConstant(lights[i].sigma_px * lights[i].sigma_px);
  }
  const Matrix12d& P = prior.covariance;
  // The prior's sigmas scale the convergence test.
  const Vector12d prior_sigma = P.diagonal().cwiseSqrt().cwiseMax(1e-12);
  TrackState x = prior;
  Eigen::MatrixXd H, K;
  Eigen::VectorXd h;
  Vector12d delta = Vector12d::Zero();
  for (int it = 0; it < options.max_iterations; ++it) {
    if (!Linearise(camera, x, lights, &h, &H)) return out;
    Eigen::MatrixXd S = H * P * H.transpose();
    S.diagonal() += r_diag;
    const Eigen::LLT<Eigen::MatrixXd> llt(S);
    if (llt.info() != Eigen::Success) return out;
    const Eigen::VectorXd innovation = z - h + H * delta;
    if (it == 0) out.nis = (z - h).dot(llt.solve(z - h));
    K = P * H.transpose() * llt.solve(Eigen::MatrixXd::Identity(n, n));
    const Vector12d next = K * innovation;
    if (!next.allFinite()) return out;
    const double step = ((next - delta).cwiseQuotient(prior_sigma)).cwiseAbs().maxCoeff();
    delta = next;
    x = Retract(prior, delta);
    out.iterations = it + 1;
    if (step < options.convergence_sigmas) break;
  }
  if (out.iterations == 0) return out;
  // The covariance at the last linearisation (H and K of the last iterate).
  const Matrix12d I_KH = Matrix12d::Identity() - K * H;
  Matrix12d updated =
      I_KH * P * I_KH.transpose() + K * r_diag.asDiagonal() * K.transpose();
  x.covariance = 0.5 * (updated + updated.transpose());
  out.state = x;
  out.ok = x.covariance.allFinite();
  return out;
}

}  // namespace dockbench::track::internal

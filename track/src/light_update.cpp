#include "light_update.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "dockbench/pose/euler.h"
#include "dockbench/pose/projection_jacobian.h"
#include "motion.h"

namespace dockbench::track::internal {
namespace {

// Pitch and roll of R_cam_station (radians, the paper's convention, as the
// per-frame refinement's prior takes them).
Eigen::Vector2d PitchRoll(const TrackState& x) {
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> R = x.R_station_cam.transpose();
  double yaw = 0.0, pitch = 0.0, roll = 0.0;
  YawPitchRollRadFromRotation(R.data(), &yaw, &pitch, &roll);
  return {pitch, roll};
}

double Wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

// The stacked residuals (measured - predicted) and their Jacobian in the
// pose error ([0..5]; the rest of the state does not enter) at x: every
// light's pixel, then with an attitude prior its pitch and roll (the
// derivative by central differences in the rotation error); false when a
// light cannot be projected.
bool Linearise(const CameraModel& camera, const TrackState& x,
               const std::vector<LightMeasurement>& lights,
               const std::optional<AttitudePrior>& attitude, Eigen::VectorXd* residual,
               Eigen::MatrixXd* H) {
  const int m = static_cast<int>(lights.size());
  const int rows = 2 * m + (attitude ? 2 : 0);
  residual->resize(rows);
  H->setZero(rows, 6);
  PoseJacobian J;
  for (int i = 0; i < m; ++i) {
    Eigen::Vector2d px;
    if (!PredictPixel(camera, x, lights[i].point_in_station_mm, &px, &J)) return false;
    residual->segment<2>(2 * i) = lights[i].pixel_px - px;
    H->middleRows<2>(2 * i) = J;
  }
  if (attitude) {
    const double to_rad = M_PI / 180.0;
    const Eigen::Vector2d at = PitchRoll(x);
    (*residual)(2 * m) = Wrap(attitude->pitch_deg * to_rad - at.x());
    (*residual)(2 * m + 1) = Wrap(attitude->roll_deg * to_rad - at.y());
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      StateVector d = StateVector::Zero(x.size());
      d(k) = h;
      const Eigen::Vector2d plus = PitchRoll(Retract(x, d)),
                            minus = PitchRoll(Retract(x, -d));
      (*H)(2 * m, k) = Wrap(plus.x() - minus.x()) / (2.0 * h);
      (*H)(2 * m + 1, k) = Wrap(plus.y() - minus.y()) / (2.0 * h);
    }
  }
  return residual->allFinite() && H->allFinite();
}

// The pixels' change with the lights' offsets in units of sigma_mm (rows
// as H's, 3 columns per light of the m / 3): a light's offset moves its
// pixel as the camera's opposite move does (H's pose columns).
Eigen::MatrixXd OffsetSensitivity(const Eigen::MatrixXd& H,
                                  const std::vector<LightMeasurement>& lights, int m,
                                  double sigma_mm) {
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(H.rows(), m);
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const int l = lights[i].landmark;
    if (l >= 0 && 3 * l + 3 <= m)
      G.block<2, 3>(2 * i, 3 * l) = -sigma_mm * H.block<2, 3>(2 * i, 3);
  }
  return G;
}

// The lights' NIS against what the consider analysis states: the
// innovation is H e + G u + noise, e the prior's error (noise part and
// sensitivity S to the unit offsets u), so its covariance is
// (H S + G)(H S + G)^T + H P_noise H^T + R_noise (H on the pose rows).
double ConsideredNis(const TrackState& prior, const Eigen::MatrixXd& H,
                     const Eigen::MatrixXd& G, const Eigen::VectorXd& noise_var,
                     const Eigen::VectorXd& residual, int n_lights) {
  const Eigen::MatrixXd A =
      (H * prior.layout_sensitivity.topRows<6>() + G).topRows(n_lights);
  const Eigen::MatrixXd Hl = H.topRows(n_lights);
  Eigen::MatrixXd S = A * A.transpose() +
                      Hl * prior.noise_covariance.topLeftCorner<6, 6>() * Hl.transpose();
  S.diagonal() += noise_var.head(n_lights);
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::VectorXd r = residual.head(n_lights);
  return r.dot(llt.solve(r));
}

// Joseph's form of a covariance P through an update of gain K and pose
// Jacobian H (I - K H with H's zero columns beyond the pose), with
// measurement variances var: symmetric and positive for any gain.
StateMatrix JosephUpdate(const Eigen::MatrixXd& K, const Eigen::MatrixXd& H,
                         const StateMatrix& P, const Eigen::VectorXd& var) {
  const int n = static_cast<int>(P.rows());
  StateMatrix I_KH = StateMatrix::Identity(n, n);
  I_KH.leftCols<6>() -= K * H;
  const StateMatrix updated =
      I_KH * P * I_KH.transpose() + K * var.asDiagonal() * K.transpose();
  return 0.5 * (updated + updated.transpose());
}

}  // namespace

bool PredictPixel(const CameraModel& camera, const TrackState& x,
                  const Eigen::Vector3d& point, Eigen::Vector2d* pixel,
                  PoseJacobian* jacobian) {
  const Eigen::Matrix3d Rt = x.R_station_cam.transpose();
  const Eigen::Vector3d in_cam = Rt * (point - x.p_station_cam_mm);
  Eigen::Matrix<double, 2, 3> d_pixel;
  if (!ProjectWithJacobian(camera, in_cam, pixel, &d_pixel)) return false;
  // in_cam = Exp(-dtheta) R^T (point - p - dp): d/d dtheta = [in_cam]x,
  // d/d dp = -R^T; the rates do not enter.
  jacobian->leftCols<3>() = d_pixel * Skew(in_cam);
  jacobian->rightCols<3>() = -d_pixel * Rt;
  return pixel->allFinite() && jacobian->allFinite();
}

bool PredictLightAt(const CameraModel& camera, const TrackState& x,
                    const Eigen::Vector3d& point, PredictedLight* light) {
  PoseJacobian H;
  if (!PredictPixel(camera, x, point, &light->pixel_px, &H)) return false;
  light->covariance = H * x.covariance.topLeftCorner<6, 6>() * H.transpose();
  light->depth_mm = (x.R_station_cam.transpose() * (point - x.p_station_cam_mm)).z();
  return true;
}

UpdateResult IteratedUpdate(const CameraModel& camera, const TrackState& prior,
                            const std::vector<LightMeasurement>& lights,
                            const TrackerOptions& options) {
  UpdateResult out;
  const int n_lights = 2 * static_cast<int>(lights.size());
  const auto& attitude = options.attitude_prior;
  const int n = n_lights + (attitude ? 2 : 0);
  Eigen::VectorXd r_diag(n), noise_var(n);
  for (std::size_t i = 0; i < lights.size(); ++i) {
    r_diag.segment<2>(2 * i).setConstant(lights[i].sigma_px * lights[i].sigma_px);
    noise_var.segment<2>(2 * i).setConstant(std::pow(lights[i].noise_sigma_px, 2));
  }
  if (attitude) {
    r_diag.tail<2>().setConstant(std::pow(attitude->sigma_deg * M_PI / 180.0, 2));
    noise_var.tail<2>() = r_diag.tail<2>();
  }
  // The consider analysis (TrackState::layout_sensitivity), m unit offsets.
  const int m = static_cast<int>(prior.layout_sensitivity.cols());
  const bool consider = prior.ConsidersLayout();
  const StateMatrix& P = prior.covariance;
  // The prior's sigmas scale the convergence test.
  const StateVector prior_sigma = P.diagonal().cwiseSqrt().cwiseMax(1e-12);
  TrackState x = prior;
  Eigen::MatrixXd H, K;
  Eigen::VectorXd residual;
  StateVector delta = StateVector::Zero(prior.size());
  for (int it = 0; it < options.max_iterations; ++it) {
    if (!Linearise(camera, x, lights, attitude, &residual, &H)) return out;
    // P H^T and H P H^T from P's pose columns: H is zero beyond them.
    const Eigen::MatrixXd PHt = P.leftCols<6>() * H.transpose();
    Eigen::MatrixXd S = H * PHt.topRows<6>();
    S.diagonal() += r_diag;
    const Eigen::LLT<Eigen::MatrixXd> llt(S);
    if (llt.info() != Eigen::Success) return out;
    if (it == 0) {
      // The lights' NIS alone: the attitude prior is not a measurement of
      // the camera's.
      const Eigen::VectorXd r = residual.head(n_lights);
      out.nis = r.dot(S.topLeftCorner(n_lights, n_lights).llt().solve(r));
      // The filter's own where the consider analysis' is not positive
      // definite (it always is, to rounding).
      const double considered =
          consider
              ? ConsideredNis(prior, H,
                              OffsetSensitivity(H, lights, m, options.layout_sigma_mm),
                              noise_var, residual, n_lights)
              : NAN;
      if (std::isfinite(considered)) out.nis = considered;
      out.joint_nis = residual.dot(llt.solve(residual));
    }
    K = PHt * llt.solve(Eigen::MatrixXd::Identity(n, n));
    const StateVector next = K * (residual + H * delta.head<6>());
    if (!next.allFinite()) return out;
    const double step = ((next - delta).cwiseQuotient(prior_sigma)).cwiseAbs().maxCoeff();
    delta = next;
    x = Retract(prior, delta);
    out.iterations = it + 1;
    if (step < options.convergence_sigmas) break;
  }
  if (out.iterations == 0) return out;
  // The covariance at the last linearisation (H and K of the last iterate).
  x.covariance = JosephUpdate(K, H, P, r_diag);
  if (consider) {
    // The consider analysis through the same gain: the noise's covariance
    // with the pixels' own noise, the sensitivity (I - K H) S - K G.
    x.noise_covariance = JosephUpdate(K, H, prior.noise_covariance, noise_var);
    x.layout_sensitivity = prior.layout_sensitivity -
                           K * (H * prior.layout_sensitivity.topRows<6>() +
                                OffsetSensitivity(H, lights, m, options.layout_sigma_mm));
  }
  out.state = x;
  out.ok = x.covariance.allFinite() && x.noise_covariance.allFinite() &&
           x.layout_sensitivity.allFinite();
  return out;
}

}  // namespace dockbench::track::internal

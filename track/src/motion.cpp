#include "motion.h"

#include <cmath>

namespace dockbench::track::internal {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

}  // namespace

TrackState Retract(const TrackState& x, const Vector12d& delta) {
  TrackState out = x;
  out.R_station_cam = x.R_station_cam * RotationFromAngleAxis(delta.segment<3>(0));
  out.p_station_cam_mm += delta.segment<3>(3);
  out.w_cam_rad_s += delta.segment<3>(6);
  out.v_cam_mm_s += delta.segment<3>(9);
  return out;
}

Vector12d Difference(const TrackState& a, const TrackState& b) {
  Vector12d d;
  d.segment<3>(0) = AngleAxisFromRotation(b.R_station_cam.transpose() * a.R_station_cam);
  d.segment<3>(3) = a.p_station_cam_mm - b.p_station_cam_mm;
  d.segment<3>(6) = a.w_cam_rad_s - b.w_cam_rad_s;
  d.segment<3>(9) = a.v_cam_mm_s - b.v_cam_mm_s;
  return d;
}

Prediction Predict(const TrackState& x, double dt, const TrackerOptions& options) {
  Prediction out;
  const Eigen::Matrix3d turn = RotationFromAngleAxis(x.w_cam_rad_s * dt);
  // The camera moves along its velocity as it turns: the path's chord is
  // taken in the axes halfway through the step.
  const Eigen::Matrix3d half = RotationFromAngleAxis(0.5 * dt * x.w_cam_rad_s);
  const Eigen::Matrix3d& R = x.R_station_cam;
  out.state = x;
  out.state.time_s = x.time_s + dt;
  out.state.R_station_cam = NearestRotation(R * turn);
  out.state.p_station_cam_mm = x.p_station_cam_mm + R * half * x.v_cam_mm_s * dt;

  Matrix12d& F = out.transition;
  F.setIdentity();
  F.block<3, 3>(0, 0) = turn.transpose();
  F.block<3, 3>(0, 6) = dt * Eigen::Matrix3d::Identity();
  F.block<3, 3>(3, 0) = -R * Skew(half * x.v_cam_mm_s * dt);
  F.block<3, 3>(3, 9) = R * half * dt;

  // White acceleration of density q over dt: position dt^3/3, cross
  // dt^2/2, velocity dt (the rates in camera axes, the position in the
  // station's).
  const double qa = std::pow(1000.0 * options.accel_noise_m_s2, 2);
  const double qw = std::pow(kDegToRad * options.angular_accel_noise_deg_s2, 2);
  const double d3 = dt * dt * dt / 3.0, d2 = dt * dt / 2.0;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  Matrix12d Q = Matrix12d::Zero();
  Q.block<3, 3>(0, 0) = qw * d3 * I;
  Q.block<3, 3>(0, 6) = qw * d2 * I;
  Q.block<3, 3>(6, 0) = qw * d2 * I;
  Q.block<3, 3>(6, 6) = qw * dt * I;
  Q.block<3, 3>(3, 3) = qa * d3 * I;
  Q.block<3, 3>(3, 9) = qa * d2 * R;
  Q.block<3, 3>(9, 3) = qa * d2 * R.transpose();
  Q.block<3, 3>(9, 9) = qa * dt * I;
  const auto propagate = [&](const Matrix12d& P) -> Matrix12d {
    const Matrix12d next = F * P * F.transpose() + Q;
    return 0.5 * (next + next.transpose());
  };
  out.state.covariance = propagate(x.covariance);
  // The consider analysis: the noise's part grows as the filter's does; the
  // lights' offsets are constants, so only the state's side moves.
  if (x.ConsidersLayout()) {
    out.state.noise_covariance = propagate(x.noise_covariance);
    out.state.layout_sensitivity = F * x.layout_sensitivity;
  }
  return out;
}

}  // namespace dockbench::track::internal

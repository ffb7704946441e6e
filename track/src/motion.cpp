#include "motion.h"

#include <array>
#include <cmath>

namespace dockbench::track::internal {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// Singer's noise integral for u = beta dt <= 1: Gauss-Legendre on 8 points,
// whose error on these smooth integrands over a short step is at rounding;
// the closed form cancels there (its terms are u^k / beta^5 for a result
// of order dt^5).
Eigen::Matrix3d SingerNoiseByQuadrature(double beta, double dt) {
  static constexpr std::array<double, 4> kX = {0.1834346424956498, 0.5255324099163290,
                                               0.7966664774136267, 0.9602898564975363};
  static constexpr std::array<double, 4> kW = {0.3626837833783620, 0.3137066458778873,
                                               0.2223810344533745, 0.1012285362903763};
  Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 4; ++i)
    for (const double sign : {-1.0, 1.0}) {
      const double s = 0.5 * dt * (1.0 + sign * kX[i]);
      const double e = std::exp(-beta * s), c1 = -std::expm1(-beta * s) / beta;
      const double c2 = (s - c1) / beta;
      const Eigen::Vector3d g(c2, c1, e);
      q += 0.5 * dt * kW[i] * g * g.transpose();
    }
  return q;
}

// The same in closed form, for u = beta dt > 1 (each integral of products of
// 1, beta s and exp(-beta s) over the step).
Eigen::Matrix3d SingerNoiseClosedForm(double beta, double dt) {
  const double u = beta * dt, E = std::exp(-u);
  const double i0 = 1.0 - E;               // beta int e
  const double i00 = 0.5 * (1.0 - E * E);  // beta int e^2
  const double is = 1.0 - E * (1.0 + u);   // beta^2 int s e
  const double b2 = beta * beta, b3 = b2 * beta;
  Eigen::Matrix3d q;
  q(2, 2) = i00 / beta;
  q(1, 2) = (i0 - i00) / b2;
  q(1, 1) = (u - 2.0 * i0 + i00) / b3;
  q(0, 2) = (is - i0 + i00) / b3;
  q(0, 1) = (0.5 * u * u - is - u + 2.0 * i0 - i00) / (b3 * beta);
  q(0, 0) = (u * u * u / 3.0 + u + i00 - u * u + 2.0 * is - 2.0 * i0) / (b3 * b2);
  q(2, 1) = q(1, 2);
  q(2, 0) = q(0, 2);
  q(1, 0) = q(0, 1);
  return q;
}

}  // namespace

SingerStep SingerOverStep(double beta, double dt) {
  SingerStep out;
  const double u = beta * dt;
  out.decay = std::exp(-u);
  out.c1 = -std::expm1(-u) / beta;
  // (u - 1 + exp(-u)) / beta^2, by its series where it cancels.
  out.c2 = u < 1e-3 ? dt * dt * (0.5 - u / 6.0 + u * u / 24.0) : (dt - out.c1) / beta;
  out.unit_noise =
      u <= 1.0 ? SingerNoiseByQuadrature(beta, dt) : SingerNoiseClosedForm(beta, dt);
  return out;
}

TrackState Retract(const TrackState& x, const StateVector& delta) {
  TrackState out = x;
  out.R_station_cam = x.R_station_cam * RotationFromAngleAxis(delta.segment<3>(0));
  out.p_station_cam_mm += delta.segment<3>(3);
  out.w_cam_rad_s += delta.segment<3>(6);
  out.v_cam_mm_s += delta.segment<3>(9);
  if (delta.size() == 18) {
    out.alpha_cam_rad_s2 += delta.segment<3>(12);
    out.a_cam_mm_s2 += delta.segment<3>(15);
  }
  return out;
}

StateVector Difference(const TrackState& a, const TrackState& b) {
  StateVector d(b.size());
  d.segment<3>(0) = AngleAxisFromRotation(b.R_station_cam.transpose() * a.R_station_cam);
  d.segment<3>(3) = a.p_station_cam_mm - b.p_station_cam_mm;
  d.segment<3>(6) = a.w_cam_rad_s - b.w_cam_rad_s;
  d.segment<3>(9) = a.v_cam_mm_s - b.v_cam_mm_s;
  if (d.size() == 18) {
    d.segment<3>(12) = a.alpha_cam_rad_s2 - b.alpha_cam_rad_s2;
    d.segment<3>(15) = a.a_cam_mm_s2 - b.a_cam_mm_s2;
  }
  return d;
}

namespace {

// Singer's share of the process noise: its driving density 2 sigma^2 / tau
// keeps the accelerations' variance at sigma^2. [turn, rate, angular
// acceleration] sit at 0, 6, 12, [position (station axes), velocity,
// acceleration] at 3, 9, 15.
void AddSingerNoise(const SingerStep& sg, const Eigen::Matrix3d& R,
                    const TrackerOptions& options, StateMatrix* Q) {
  const double tau = options.manoeuvre_time_s;
  const double sa = 1000.0 * options.manoeuvre_accel_m_s2;
  const double sw = kDegToRad * options.manoeuvre_angular_accel_deg_s2;
  const std::array<int, 3> rot = {0, 6, 12}, lin = {3, 9, 15};
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double u = sg.unit_noise(i, j) * 2.0 / tau;
      Q->block<3, 3>(rot[i], rot[j]) += u * sw * sw * I;
      // The position's axes are the station's: R maps camera axes to them.
      const Eigen::Matrix3d axes = i == 0 && j > 0   ? R
                                   : j == 0 && i > 0 ? Eigen::Matrix3d(R.transpose())
                                                     : I;
      Q->block<3, 3>(lin[i], lin[j]) += u * sa * sa * axes;
    }
}

}  // namespace

Prediction Predict(const TrackState& x, double dt, const TrackerOptions& options) {
  const int n = x.size();
  const bool singer = n == 18;
  SingerStep sg;
  if (singer) sg = SingerOverStep(1.0 / options.manoeuvre_time_s, dt);
  // The step's turn and path: the rates' dt, and Singer's accelerations' c2.
  Eigen::Vector3d turn_vector = x.w_cam_rad_s * dt, chord = x.v_cam_mm_s * dt;
  if (singer) {
    turn_vector += sg.c2 * x.alpha_cam_rad_s2;
    chord += sg.c2 * x.a_cam_mm_s2;
  }
  Prediction out;
  const Eigen::Matrix3d turn = RotationFromAngleAxis(turn_vector);
  // The camera moves along its velocity as it turns: the path's chord is
  // taken in the axes halfway through the step.
  const Eigen::Matrix3d half = RotationFromAngleAxis(0.5 * turn_vector);
  const Eigen::Matrix3d& R = x.R_station_cam;
  out.state = x;
  out.state.time_s = x.time_s + dt;
  out.state.R_station_cam = NearestRotation(R * turn);
  out.state.p_station_cam_mm = x.p_station_cam_mm + R * half * chord;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  StateMatrix& F = out.transition;
  F.setIdentity(n, n);
  F.block<3, 3>(0, 0) = turn.transpose();
  F.block<3, 3>(0, 6) = dt * I;
  F.block<3, 3>(3, 0) = -R * Skew(half * chord);
  F.block<3, 3>(3, 9) = R * half * dt;
  if (singer) {
    out.state.w_cam_rad_s += sg.c1 * x.alpha_cam_rad_s2;
    out.state.v_cam_mm_s += sg.c1 * x.a_cam_mm_s2;
    out.state.alpha_cam_rad_s2 *= sg.decay;
    out.state.a_cam_mm_s2 *= sg.decay;
    F.block<3, 3>(0, 12) = sg.c2 * I;
    F.block<3, 3>(3, 15) = sg.c2 * R * half;
    F.block<3, 3>(6, 12) = sg.c1 * I;
    F.block<3, 3>(9, 15) = sg.c1 * I;
    F.block<3, 3>(12, 12) = sg.decay * I;
    F.block<3, 3>(15, 15) = sg.decay * I;
  }

  // White acceleration of density q over dt: position dt^3/3, cross
  // dt^2/2, velocity dt (the rates in camera axes, the position in the
  // station's).
  const double qa = std::pow(1000.0 * options.accel_noise_m_s2, 2);
  const double qw = std::pow(kDegToRad * options.angular_accel_noise_deg_s2, 2);
  const double d3 = dt * dt * dt / 3.0, d2 = dt * dt / 2.0;
  StateMatrix Q = StateMatrix::Zero(n, n);
  Q.block<3, 3>(0, 0) = qw * d3 * I;
  Q.block<3, 3>(0, 6) = qw * d2 * I;
  Q.block<3, 3>(6, 0) = qw * d2 * I;
  Q.block<3, 3>(6, 6) = qw * dt * I;
  Q.block<3, 3>(3, 3) = qa * d3 * I;
  Q.block<3, 3>(3, 9) = qa * d2 * R;
  Q.block<3, 3>(9, 3) = qa * d2 * R.transpose();
  Q.block<3, 3>(9, 9) = qa * dt * I;
  if (singer) AddSingerNoise(sg, R, options, &Q);
  const auto propagate = [&](const StateMatrix& P) -> StateMatrix {
    const StateMatrix next = F * P * F.transpose() + Q;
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

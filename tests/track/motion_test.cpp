// The motion models' prediction (track/src/motion.h): Singer's step against
// a brute-force integral of its definition, and both models' covariance
// composing over split steps as a linear model's exact discretisation must.
#include "motion.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dockbench::track::internal {
namespace {

// int_0^dt g g^T, g(s) = [c2(s), c1(s), exp(-beta s)] (how a unit
// acceleration at time dt - s moves position, rate and itself by dt), by
// the midpoint rule on 20000 points with c1, c2 in long double.
Eigen::Matrix3d BruteForceNoise(double beta, double dt) {
  const int n = 20000;
  const long double h = static_cast<long double>(dt) / n, b = beta;
  Eigen::Matrix<long double, 3, 3> q = Eigen::Matrix<long double, 3, 3>::Zero();
  for (int i = 0; i < n; ++i) {
    const long double s = (i + 0.5L) * h, e = std::exp(-b * s);
    const long double c1 = -std::expm1(-b * s) / b, c2 = (s - c1) / b;
    const Eigen::Matrix<long double, 3, 1> g(c2, c1, e);
    q += h * g * g.transpose();
  }
  return q.cast<double>();
}

TEST(Motion, SingersNoiseIsItsIntegralOnBothSidesOfTheSwitch) {
  for (const double u : {0.003, 0.3, 1.0, 1.0000001, 3.0, 40.0}) {
    const double beta = 1.0 / 1.5, dt = u / beta;
    SCOPED_TRACE(u);
    const SingerStep step = SingerOverStep(beta, dt);
    const Eigen::Matrix3d truth = BruteForceNoise(beta, dt);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(step.unit_noise(i, j) / truth(i, j), 1.0, 1e-6) << i << j;
    EXPECT_NEAR(step.decay, std::exp(-u), 1e-15);
    EXPECT_NEAR(step.c1, (1.0 - std::exp(-u)) / beta, 1e-12 * dt);
    EXPECT_NEAR(step.c2, (u - 1.0 + std::exp(-u)) / (beta * beta), 1e-9 * dt * dt);
  }
}

// At rest (turned, so that the position's station axes differ from the
// rates' camera axes) the models are linear and exact: two half steps give
// one step's state and covariance.
TEST(Motion, TwoHalfStepsAreOneStepAtRest) {
  for (const MotionModel model : {MotionModel::kConstantVelocity, MotionModel::kSinger}) {
    SCOPED_TRACE(MotionModelName(model));
    TrackerOptions o;
    o.motion_model = model;
    TrackState x;
    const int n = StateSize(model);
    x.covariance = StateMatrix::Identity(n, n);
    x.p_station_cam_mm = {100.0, -50.0, -6000.0};
    x.R_station_cam = RotationFromAngleAxis(Eigen::Vector3d(0.3, -0.2, 1.1));
    const double dt = 0.4;
    const TrackState once = Predict(x, dt, o).state;
    const TrackState twice = Predict(Predict(x, dt / 2, o).state, dt / 2, o).state;
    EXPECT_EQ(once.size(), n);
    EXPECT_LT((once.covariance - twice.covariance).norm(), 1e-9 * once.covariance.norm());
    EXPECT_LT((once.p_station_cam_mm - twice.p_station_cam_mm).norm(), 1e-9);
  }
}

// Singer's accelerations stay at their stationary spread, and a known
// acceleration moves the state as its integral says.
TEST(Motion, SingersAccelerationKeepsItsSpreadAndMovesTheRates) {
  TrackerOptions o;
  o.motion_model = MotionModel::kSinger;
  o.manoeuvre_accel_m_s2 = 0.2;
  o.manoeuvre_angular_accel_deg_s2 = 3.0;
  o.manoeuvre_time_s = 2.0;
  TrackState x;
  x.covariance = StateMatrix::Zero(18, 18);
  const double sa = 1000.0 * o.manoeuvre_accel_m_s2, sw = 3.0 * M_PI / 180.0;
  x.covariance.block<3, 3>(12, 12) = sw * sw * Eigen::Matrix3d::Identity();
  x.covariance.block<3, 3>(15, 15) = sa * sa * Eigen::Matrix3d::Identity();
  x.a_cam_mm_s2 = {100.0, 0.0, 0.0};
  for (int k = 0; k < 90; ++k) x = Predict(x, 1.0 / 30.0, o).state;
  EXPECT_NEAR(x.covariance(15, 15) / (sa * sa), 1.0, 1e-9);
  EXPECT_NEAR(x.covariance(12, 12) / (sw * sw), 1.0, 1e-9);
  // After 3 s: a = 100 exp(-1.5), v = 100 tau (1 - exp(-1.5)).
  EXPECT_NEAR(x.a_cam_mm_s2.x(), 100.0 * std::exp(-1.5), 1e-9);
  EXPECT_NEAR(x.v_cam_mm_s.x(), 200.0 * (1.0 - std::exp(-1.5)), 1e-9);
  EXPECT_NEAR(x.p_station_cam_mm.x(), 200.0 * (3.0 - 2.0 * (1.0 - std::exp(-1.5))), 1e-9);
}

}  // namespace
}  // namespace dockbench::track::internal

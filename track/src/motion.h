// The motion models on the tracker's error state (tracker.h): the state's
// retraction and difference, and the prediction over a time step with its
// transition and process noise.
#pragma once

#include "dockbench/track/tracker.h"

namespace dockbench::track::internal {

// [a]x: the cross product with a as a matrix.
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

// x boxplus delta (delta of x's size): the rotation by its right increment,
// the rest added. The covariance is x's.
TrackState Retract(const TrackState& x, const StateVector& delta);
// a boxminus b (both of one size): the delta with Retract(b, delta) == a.
StateVector Difference(const TrackState& a, const TrackState& b);

struct Prediction {
  TrackState state;
  StateMatrix transition;  // d(error after) / d(error before)
};
// The state dt_s later (dt_s > 0): the camera turns by its rate and moves by
// its velocity along the way, the rates constant (or, with Singer's model,
// changed by accelerations that decay over manoeuvre_time_s); the
// covariance grows by the white acceleration's noise integrated over the
// step (options' densities), and Singer's accelerations' noise.
Prediction Predict(const TrackState& x, double dt_s, const TrackerOptions& options);

// Singer's acceleration over dt_s on one axis, beta = 1 / manoeuvre_time_s:
// how the position and rate move with it (c2, c1; its own decay is
// exp(-beta dt)), and its noise's covariance of [position, rate,
// acceleration] for a unit driving density.
struct SingerStep {
  double c1 = 0.0, c2 = 0.0, decay = 1.0;
  Eigen::Matrix3d unit_noise = Eigen::Matrix3d::Zero();
};
SingerStep SingerOverStep(double beta, double dt_s);

}  // namespace dockbench::track::internal

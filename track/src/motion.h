// The constant-velocity motion model on the tracker's error state
// (tracker.h): the state's retraction and difference, and the prediction
// over a time step with its transition and process noise.
#pragma once

#include "dockbench/track/tracker.h"

namespace dockbench::track::internal {

// [a]x: the cross product with a as a matrix.
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

// x boxplus delta: the rotation by its right increment, the rest added. The
// covariance is x's.
TrackState Retract(const TrackState& x, const Vector12d& delta);
// a boxminus b: the delta with Retract(b, delta) == a.
Vector12d Difference(const TrackState& a, const TrackState& b);

struct Prediction {
  TrackState state;
  Matrix12d transition = Matrix12d::Identity();  // d(error after) / d(error before)
};
// The state dt_s later (dt_s > 0): the camera turns by its rate and moves by
// its velocity along the way, rates constant; the covariance grows by the
// white acceleration's noise integrated over the step (options' densities).
Prediction Predict(const TrackState& x, double dt_s, const TrackerOptions& options);

}  // namespace dockbench::track::internal

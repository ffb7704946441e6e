// The tracker's measurement model and update: a station light's pixel at a
// state, its Jacobian in the error state, and the iterated update on a set
// of identified lights.
#pragma once

#include <vector>

#include "dockbench/track/tracker.h"

namespace dockbench::track::internal {

// d pixel / d the error state's pose part ([0..5]): a light's pixel does
// not see the rates or accelerations, so the rest of its row is zero and the
// update works on the covariance's pose columns only.
using PoseJacobian = Eigen::Matrix<double, 2, 6>;

// The pixel of a station point (mm) at state x and d pixel / d pose error;
// false when the camera model cannot project it (behind the camera, no path
// through the port).
bool PredictPixel(const CameraModel& camera, const TrackState& x,
                  const Eigen::Vector3d& point_in_station_mm, Eigen::Vector2d* pixel,
                  PoseJacobian* jacobian);
// The same point's pixel with its covariance from the state's (H P H^T)
// and its depth in the camera (mm), into *light (its id left as it is);
// false when it cannot be projected.
bool PredictLightAt(const CameraModel& camera, const TrackState& x,
                    const Eigen::Vector3d& point_in_station_mm, PredictedLight* light);

struct LightMeasurement {
  Eigen::Vector3d point_in_station_mm = Eigen::Vector3d::Zero();
  Eigen::Vector2d pixel_px = Eigen::Vector2d::Zero();
  double sigma_px = 1.0;  // as the filter weighs it, the layout's error included
  // The pixel's own noise, and the light's index in the layout: the consider
  // analysis's (TrackState::layout_sensitivity).
  double noise_sigma_px = 1.0;
  int landmark = -1;
};

struct UpdateResult {
  bool ok = false;  // false: a light became unprojectable, or no finite step
  TrackState state;
  double nis = 0.0;  // at the prior
  // The same with the attitude prior's residual, jointly: a start
  // hypothesis's cost (deciding.cpp).
  double joint_nis = 0.0;
  int iterations = 0;
};

// Gauss-Newton on the prior and the lights' pixels, relinearised at each
// iterate (the iterated Kalman update); the covariance from the last
// linearisation (Joseph form). With the prior's consider analysis
// (TrackState::layout_sensitivity) the same gain carries it: the noise's
// covariance through the pixels' own noise, the sensitivity through the
// lights' offsets; the NIS is then against the stated covariance and the
// offsets.
UpdateResult IteratedUpdate(const CameraModel& camera, const TrackState& prior,
                            const std::vector<LightMeasurement>& lights,
                            const TrackerOptions& options);

}  // namespace dockbench::track::internal

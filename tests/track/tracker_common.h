// What the tracker's tests share: the pool camera and station, a tracker
// of given options, and the pose error against truth.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "dockbench/track/tracker.h"
#include "fixtures.h"
#include "track_sim.h"

namespace dockbench::track::test_common {

using track_sim::TruthFrame;

inline CameraModel PoolCamera() {
  return test_fixtures::FixtureCamera("donn_pool_720x576");
}
inline Layout PoolLayout() {
  return test_fixtures::FixtureLayout("donn_pool_station_drawing");
}

// Truth minus estimate in the tracker's pose error (rotation rad, camera
// axes; position mm, station axes).
inline Eigen::Matrix<double, 6, 1> PoseError(const TruthFrame& truth,
                                             const TrackState& x) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = AngleAxisFromRotation(x.R_station_cam.transpose() * truth.R_station_cam);
  e.tail<3>() = truth.p_station_cam_mm - x.p_station_cam_mm;
  return e;
}

inline Tracker MakeTracker(const TrackerOptions& options,
                           const CameraModel& camera = PoolCamera(),
                           const Layout& layout = PoolLayout()) {
  std::string error;
  auto t = Tracker::Create(camera, layout, options, &error);
  EXPECT_TRUE(t) << error;
  return std::move(*t);
}

}  // namespace dockbench::track::test_common

// How differently two calibrations of the same camera map the world to
// pixels: over a grid of pixels of camera A, the ray of A projected through
// camera B (a central camera: the depth does not matter), and the distance
// to the pixel. This is what a user checks after re-calibrating, and what
// decides whether two calibrations are interchangeable.
#pragma once

#include <string>
#include <vector>

#include "dockbench/pose/camera.h"

namespace dockbench::calib {

// The finest comparison grid: 1e7 points (a 4000 x 2500 image at 1 px).
constexpr double kMaxCompareGridPoints = 1e7;

struct ProjectionDifference {
  int grid_points = 0, compared = 0;  // compared: both models valid there
  double mean_px = 0.0, rms_px = 0.0, max_px = 0.0;
  double max_at_u_px = 0.0, max_at_v_px = 0.0;
  std::string message;  // why nothing could be compared
};

// A grid of `step_px` spacing over A's image; the two cameras must have the
// same image size.
ProjectionDifference CompareProjections(const CameraModel& a, const CameraModel& b,
                                        double step_px = 20.0);

// The same after the rotation of B's frame that best aligns the two (as
// mrcal's projection difference does): two calibrations of one camera
// differ in cx, cy partly by a small rotation of the camera frame that every
// view's pose absorbed, which is no difference in what the camera sees.
// `rotation_deg` is that rotation's angle.
ProjectionDifference CompareProjectionsAligned(const CameraModel& a, const CameraModel& b,
                                               double step_px = 20.0,
                                               double* rotation_deg = nullptr);

}  // namespace dockbench::calib

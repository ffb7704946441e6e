// A docking approach over time, for rendered footage with truth (`dockbench
// render --trajectory`) and the tracker's tests: the camera closes from
// from_m to to_m in front of the station at speed_m_s, swaying, heaving and
// surging around its line, yawing, pitching and rolling, at fps frames a
// second, through the last metres where the ring leaves the frame.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dockbench/pose/rigid3.h"

namespace dockbench::render {

struct DockingTrajectory {
  double from_m = 15.0, to_m = 0.4, speed_m_s = 0.5, fps = 30.0;
  // Oscillations about the approach line (amplitudes; periods of 8-20 s, as
  // a vehicle holding station in a current).
  double sway_mm = 150.0, heave_mm = 80.0, surge_mm = 40.0;
  double yaw_deg = 2.5, pitch_deg = 1.5, roll_deg = 1.0;
  // Buffeting: a white acceleration of this density on every axis about the
  // oscillating line (m/s^2 and deg/s^2 per root second, the tracker's
  // accel_noise units), the position in the station's axes, the turn in the
  // camera's, held near the line by a slow spring (a 10 s period, damping
  // 0.7) as a vehicle's controller would, drawn from seed. The oscillation
  // alone is smooth: over 1/30 s a constant-velocity model mispredicts it by
  // a tenth of a millimetre, far less than any process noise that follows it
  // states, so a filter's innovations there say little about its
  // covariance; the buffeting is motion such a model describes.
  double buffeting_accel_m_s2 = 0.0, buffeting_angular_deg_s2 = 0.0;
  std::uint64_t seed = 1;
  // Positive, finite, from_m > to_m, at most 1e6 frames; *error names the field.
  bool Validate(std::string* error) const;
  // The six oscillation amplitudes times scale (0: a straight approach; the
  // buffeting is not the oscillation's and stays).
  void ScaleOscillation(double scale);
};

struct TimedPose {
  double time_s = 0.0;
  Rigid3d cam_from_station;
};

// The frames' poses, frame k at k / fps.
std::vector<TimedPose> DockingApproach(const DockingTrajectory& trajectory);

}  // namespace dockbench::render

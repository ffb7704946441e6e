#include "dockbench/render/trajectory.h"

#include <cmath>

namespace dockbench::render {

bool DockingTrajectory::Validate(std::string* error) const {
  auto fail = [&](const char* why) {
    *error = why;
    return false;
  };
  for (double v : {from_m, to_m, speed_m_s, fps, sway_mm, heave_mm, surge_mm, yaw_deg,
                   pitch_deg, roll_deg})
    if (!std::isfinite(v)) return fail("every value must be finite");
  if (!(to_m > 0.0 && from_m > to_m && from_m <= 1000.0))
    return fail("from_m, to_m: 0 < to_m < from_m <= 1000 m");
  if (!(speed_m_s > 0.0 && speed_m_s <= 100.0)) return fail("speed_m_s: in (0, 100] m/s");
  if (!(fps > 0.0 && fps <= 1000.0)) return fail("fps: in (0, 1000]");
  if ((from_m - to_m) / speed_m_s * fps > 1e6) return fail("more than 1e6 frames");
  if (!(sway_mm >= 0.0 && heave_mm >= 0.0 && surge_mm >= 0.0 && yaw_deg >= 0.0 &&
        pitch_deg >= 0.0 && roll_deg >= 0.0 && yaw_deg < 90.0 && pitch_deg < 90.0))
    return fail("amplitudes: not negative, angles below 90 deg");
  return true;
}

std::vector<TimedPose> DockingApproach(const DockingTrajectory& d) {
  std::vector<TimedPose> out;
  constexpr double kDeg = M_PI / 180.0;
  const double duration = (d.from_m - d.to_m) / d.speed_m_s;
  const int frames = static_cast<int>(duration * d.fps) + 1;
  for (int k = 0; k < frames; ++k) {
    const double t = k / d.fps;
    const double range_mm =
        1000.0 * (d.from_m - d.speed_m_s * t) + d.surge_mm * std::sin(1.3 * t);
    // The camera in the station frame (x right, y down, z away from the
    // station towards the camera is -z), its axes turned by the angles.
    const Eigen::Vector3d p(d.sway_mm * std::sin(0.4 * t) + 100.0,
                            d.heave_mm * std::sin(0.55 * t + 1.0) - 50.0, -range_mm);
    const Eigen::Matrix3d R = RotationFromAngleAxis(Eigen::Vector3d(
                                  0, d.yaw_deg * kDeg * std::sin(0.7 * t), 0)) *
                              RotationFromAngleAxis(Eigen::Vector3d(
                                  d.pitch_deg * kDeg * std::sin(0.9 * t + 0.5), 0, 0)) *
                              RotationFromAngleAxis(Eigen::Vector3d(
                                  0, 0, d.roll_deg * kDeg * std::sin(0.3 * t)));
    TimedPose pose;
    pose.time_s = t;
    pose.cam_from_station.rotation = R.transpose();  // R is R_station_cam
    pose.cam_from_station.translation = -R.transpose() * p;
    out.push_back(pose);
  }
  return out;
}

}  // namespace dockbench::render

#include "dockbench/render/trajectory.h"

#include <cmath>
#include <random>

namespace dockbench::render {
namespace {

// The buffeting's offsets from the line at each frame: position (mm,
// station axes) and turn (rad, camera axes), each axis a damped spring
// driven by white acceleration, integrated over substeps short against a
// frame so that the frames see the continuous process.
struct Offsets {
  std::vector<Eigen::Vector3d> position_mm, turn_rad;
};

Offsets Buffeting(const DockingTrajectory& d, int frames) {
  constexpr int kSubsteps = 20;
  const double omega = 2.0 * M_PI / 10.0, zeta = 0.7;
  const double h = 1.0 / (d.fps * kSubsteps);
  // A white process of density q sampled every h: each sample's sigma is
  // sqrt(q / h).
  const double sa = 1000.0 * d.buffeting_accel_m_s2 / std::sqrt(h);
  const double sw = d.buffeting_angular_deg_s2 * M_PI / 180.0 / std::sqrt(h);
  std::mt19937_64 rng(d.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Vector3d x = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  Eigen::Vector3d phi = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
  // One substep of a spring's offset and rate under the drive (semi-implicit
  // Euler: the rate first).
  const auto step = [&](double drive_sigma, const Eigen::Vector3d& drive,
                        Eigen::Vector3d* offset, Eigen::Vector3d* rate) {
    *rate +=
        (drive_sigma * drive - 2.0 * zeta * omega * *rate - omega * omega * *offset) * h;
    *offset += *rate * h;
  };
  Offsets out;
  for (int k = 0; k < frames; ++k) {
    out.position_mm.push_back(x);
    out.turn_rad.push_back(phi);
    for (int s = 0; s < kSubsteps; ++s) {
      // A braced list draws in order: a seed gives one trajectory.
      const Eigen::Vector3d a{n01(rng), n01(rng), n01(rng)};
      const Eigen::Vector3d alpha{n01(rng), n01(rng), n01(rng)};
      step(sa, a, &x, &v);
      step(sw, alpha, &phi, &w);
    }
  }
  return out;
}

}  // namespace

void DockingTrajectory::ScaleOscillation(double scale) {
  for (double* amplitude :
       {&sway_mm, &heave_mm, &surge_mm, &yaw_deg, &pitch_deg, &roll_deg})
    *amplitude *= scale;
}

bool DockingTrajectory::Validate(std::string* error) const {
  auto fail = [&](const char* why) {
    *error = why;
    return false;
  };
  for (double v : {from_m, to_m, speed_m_s, fps, sway_mm, heave_mm, surge_mm, yaw_deg,
                   pitch_deg, roll_deg, buffeting_accel_m_s2, buffeting_angular_deg_s2})
    if (!std::isfinite(v)) return fail("every value must be finite");
  if (!(to_m > 0.0 && from_m > to_m && from_m <= 1000.0))
    return fail("from_m, to_m: 0 < to_m < from_m <= 1000 m");
  if (!(speed_m_s > 0.0 && speed_m_s <= 100.0)) return fail("speed_m_s: in (0, 100] m/s");
  if (!(fps > 0.0 && fps <= 1000.0)) return fail("fps: in (0, 1000]");
  if ((from_m - to_m) / speed_m_s * fps > 1e6) return fail("more than 1e6 frames");
  if (!(sway_mm >= 0.0 && heave_mm >= 0.0 && surge_mm >= 0.0 && yaw_deg >= 0.0 &&
        pitch_deg >= 0.0 && roll_deg >= 0.0 && yaw_deg < 90.0 && pitch_deg < 90.0))
    return fail("amplitudes: not negative, angles below 90 deg");
  // Beyond these the spring's offsets (sqrt(q / (4 zeta omega^3)): 1.2 m and 12 deg
  // 1-sigma at the bounds) take the station out of view.
  if (!(buffeting_accel_m_s2 >= 0.0 && buffeting_accel_m_s2 <= 1.0))
    return fail("buffeting_accel_m_s2: in [0, 1] m/s^2");
  if (!(buffeting_angular_deg_s2 >= 0.0 && buffeting_angular_deg_s2 <= 10.0))
    return fail("buffeting_angular_deg_s2: in [0, 10] deg/s^2");
  return true;
}

std::vector<TimedPose> DockingApproach(const DockingTrajectory& d) {
  std::vector<TimedPose> out;
  constexpr double kDeg = M_PI / 180.0;
  const double duration = (d.from_m - d.to_m) / d.speed_m_s;
  const int frames = static_cast<int>(duration * d.fps) + 1;
  const bool buffeted = d.buffeting_accel_m_s2 > 0.0 || d.buffeting_angular_deg_s2 > 0.0;
  const Offsets offsets = buffeted ? Buffeting(d, frames) : Offsets{};
  for (int k = 0; k < frames; ++k) {
    const double t = k / d.fps;
    const double range_mm =
        1000.0 * (d.from_m - d.speed_m_s * t) + d.surge_mm * std::sin(1.3 * t);
    // The camera in the station frame (x right, y down, z away from the
    // station towards the camera is -z), its axes turned by the angles.
    Eigen::Vector3d p(d.sway_mm * std::sin(0.4 * t) + 100.0,
                      d.heave_mm * std::sin(0.55 * t + 1.0) - 50.0, -range_mm);
    Eigen::Matrix3d R = RotationFromAngleAxis(
                            Eigen::Vector3d(0, d.yaw_deg * kDeg * std::sin(0.7 * t), 0)) *
                        RotationFromAngleAxis(Eigen::Vector3d(
                            d.pitch_deg * kDeg * std::sin(0.9 * t + 0.5), 0, 0)) *
                        RotationFromAngleAxis(
                            Eigen::Vector3d(0, 0, d.roll_deg * kDeg * std::sin(0.3 * t)));
    if (buffeted) {
      p += offsets.position_mm[k];
      R = R * RotationFromAngleAxis(offsets.turn_rad[k]);
    }
    TimedPose pose;
    pose.time_s = t;
    pose.cam_from_station.rotation = R.transpose();  // R is R_station_cam
    pose.cam_from_station.translation = -R.transpose() * p;
    out.push_back(pose);
  }
  return out;
}

}  // namespace dockbench::render

#include "dockbench/pose/euler.h"

#include <cmath>

namespace dockbench {
namespace {
constexpr double kDegreesPerRadian = 180.0 / M_PI;
}

Eigen::Matrix3d RotationFromYawPitchRoll(const YawPitchRollDeg& angles) {
  const double a = angles.yaw_deg / kDegreesPerRadian;
  const double b = angles.pitch_deg / kDegreesPerRadian;
  const double c = angles.roll_deg / kDegreesPerRadian;
  Eigen::Matrix3d ry, rx, rz;
  ry << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  rx << 1, 0, 0, 0, std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b);
  rz << std::cos(c), -std::sin(c), 0, std::sin(c), std::cos(c), 0, 0, 0, 1;
  return ry * rx * rz;
}

YawPitchRollDeg YawPitchRollFromRotation(const Eigen::Matrix3d& R) {
  YawPitchRollDeg out;
  const double sin_pitch = -R(1, 2);
  if (std::abs(sin_pitch) > 1.0 - 1e-12) {
    // Gimbal lock: yaw and roll turn about the same axis; give it all to yaw.
    out.pitch_deg = sin_pitch > 0 ? 90.0 : -90.0;
    out.roll_deg = 0.0;
    // With c = 0: R(0,0) = cos a, R(0,1) = sin a sin b.
    out.yaw_deg =
        std::atan2(R(0, 1) * (sin_pitch > 0 ? 1.0 : -1.0), R(0, 0)) * kDegreesPerRadian;
    return out;
  }
  const double Rm[9] = {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1),
                        R(1, 2), R(2, 0), R(2, 1), R(2, 2)};
  double yaw, pitch, roll;
  YawPitchRollRadFromRotation(Rm, &yaw, &pitch, &roll);
  out.yaw_deg = yaw * kDegreesPerRadian;
  out.pitch_deg = pitch * kDegreesPerRadian;
  out.roll_deg = roll * kDegreesPerRadian;
  return out;
}

}  // namespace dockbench

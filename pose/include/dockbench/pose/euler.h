// Yaw / pitch / roll of the station relative to the camera, as the paper
// reports orientation. Full definition and sign conventions: docs/frames.md.
//
//   R_cam_station = Ry(yaw) * Rx(pitch) * Rz(roll)
//
// with Rx, Ry, Rz right-handed rotations about the camera optical frame's
// x (right), y (down) and z (forward) axes. All three are zero when the
// station frame is parallel to the camera frame (the ring faces the camera
// squarely). Yaw turns about the vertical image axis, pitch about the
// horizontal one, roll about the line of sight.
#pragma once

#include <Eigen/Core>

namespace dockbench {

struct YawPitchRollDeg {
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;
  double roll_deg = 0.0;
};

Eigen::Matrix3d RotationFromYawPitchRoll(const YawPitchRollDeg& angles);

// Inverse of RotationFromYawPitchRoll for |pitch| < 90 deg. yaw and roll in
// (-180, 180], pitch in [-90, 90]. At pitch = +-90 deg (gimbal lock) roll is
// set to 0 and yaw carries the whole rotation about the vertical.
YawPitchRollDeg YawPitchRollFromRotation(const Eigen::Matrix3d& R_cam_station);

// The same decomposition on any scalar type (used with ceres::Jet for the
// attitude prior and the Euler-angle covariance). Radians.
template <typename T>
void YawPitchRollRadFromRotation(const T R[9] /* row-major */, T* yaw, T* pitch, T* roll);

}  // namespace dockbench

#include "dockbench/pose/internal/euler_impl.h"

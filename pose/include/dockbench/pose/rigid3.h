// The one rigid-transform type of dockbench.
//
// A Rigid3d named a_from_b maps coordinates in frame b into frame a:
//   point_in_a = a_from_b.rotation * point_in_b + a_from_b.translation.
// Translations are in millimetres wherever the station frame is involved.
// cam_from_station therefore carries R_cam_station and t_cam_station_mm, the
// position of the station origin in the camera frame, which is what the paper
// reports as X = (x, y, z).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dockbench {

struct Rigid3d {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d operator*(const Eigen::Vector3d& point) const {
    return rotation * point + translation;
  }
  Rigid3d Inverse() const;
  bool AllFinite() const;
};

// a_from_c = a_from_b * b_from_c.
Rigid3d operator*(const Rigid3d& a_from_b, const Rigid3d& b_from_c);

// Rotation exponential / logarithm map (angle-axis vector in radians).
Eigen::Matrix3d RotationFromAngleAxis(const Eigen::Vector3d& angle_axis_rad);
Eigen::Vector3d AngleAxisFromRotation(const Eigen::Matrix3d& rotation);

// Geodesic angle between two rotations, radians, in [0, pi]. NaN inputs give NaN,
// so a comparison "error < tol" fails for them.
double RotationDistanceRad(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

// Projects a 3x3 matrix onto SO(3) (nearest rotation in Frobenius norm).
Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& m);

}  // namespace dockbench

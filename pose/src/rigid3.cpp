#include "dockbench/pose/rigid3.h"

#include <Eigen/SVD>
#include <cmath>

namespace dockbench {

Rigid3d Rigid3d::Inverse() const {
  Rigid3d inv;
  inv.rotation = rotation.transpose();
  inv.translation = -(inv.rotation * translation);
  return inv;
}

bool Rigid3d::AllFinite() const {
  return rotation.allFinite() && translation.allFinite();
}

Rigid3d operator*(const Rigid3d& a_from_b, const Rigid3d& b_from_c) {
  Rigid3d a_from_c;
  a_from_c.rotation = a_from_b.rotation * b_from_c.rotation;
  a_from_c.translation = a_from_b.rotation * b_from_c.translation + a_from_b.translation;
  return a_from_c;
}

Eigen::Matrix3d RotationFromAngleAxis(const Eigen::Vector3d& angle_axis_rad) {
  const double angle = angle_axis_rad.norm();
  if (angle < 1e-12) {
    // First order keeps the derivative right near identity.
    Eigen::Matrix3d hat;
    hat << 0, -angle_axis_rad.z(), angle_axis_rad.y(), angle_axis_rad.z(), 0,
        -angle_axis_rad.x(), -angle_axis_rad.y(), angle_axis_rad.x(), 0;
    return Eigen::Matrix3d::Identity() + hat;
  }
  return Eigen::AngleAxisd(angle, angle_axis_rad / angle).toRotationMatrix();
}

Eigen::Vector3d AngleAxisFromRotation(const Eigen::Matrix3d& rotation) {
  const Eigen::AngleAxisd aa(rotation);
  return aa.angle() * aa.axis();
}

double RotationDistanceRad(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::Matrix3d d = a * b.transpose();
  // acos of the trace loses precision near 0; atan2 of sin and cos does not.
  const double cos_angle = 0.5 * (d.trace() - 1.0);
  const Eigen::Vector3d axis_sin(d(2, 1) - d(1, 2), d(0, 2) - d(2, 0), d(1, 0) - d(0, 1));
  const double sin_angle = 0.5 * axis_sin.norm();
  return std::atan2(sin_angle, cos_angle);
}

Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

}  // namespace dockbench

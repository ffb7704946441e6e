#include "dockbench/pose/projection_jacobian.h"

#include <ceres/jet.h>

namespace dockbench {
namespace {

bool ByAutodiff(const CameraModel& camera, const Eigen::Vector3d& point_in_cam,
                Eigen::Vector2d* pixel, Eigen::Matrix<double, 2, 3>* d_pixel) {
  using Jet3 = ceres::Jet<double, 3>;
  const Jet3 x[3] = {Jet3(point_in_cam.x(), 0), Jet3(point_in_cam.y(), 1),
                     Jet3(point_in_cam.z(), 2)};
  Jet3 u[2];
  if (!ProjectPoint(camera, x, u)) return false;
  for (int i = 0; i < 2; ++i) {
    (*pixel)[i] = u[i].a;
    d_pixel->row(i) = u[i].v.transpose();
  }
  return true;
}

}  // namespace

bool ProjectWithJacobian(const CameraModel& camera, const Eigen::Vector3d& point_in_cam,
                         Eigen::Vector2d* pixel, Eigen::Matrix<double, 2, 3>* d_pixel) {
  const bool closed_form =
      !camera.HasPort() && (camera.distortion_model == DistortionModel::kNone ||
                            camera.distortion_model == DistortionModel::kRadTan);
  if (!closed_form) return ByAutodiff(camera, point_in_cam, pixel, d_pixel);
  const double Z = point_in_cam.z();
  if (!(Z > 0.0)) return false;
  const double x = point_in_cam.x() / Z, y = point_in_cam.y() / Z;
  // d(xd, yd) / d(x, y) of DistortRadTan, k = (k1, k2, p1, p2, k3, k4, k5, k6).
  double xd = x, yd = y;
  Eigen::Matrix2d d_distorted = Eigen::Matrix2d::Identity();
  if (camera.distortion_model == DistortionModel::kRadTan) {
    const auto& k = camera.distortion;
    const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
    const double num = 1.0 + k[0] * r2 + k[1] * r4 + k[4] * r6;
    const double den = 1.0 + k[5] * r2 + k[6] * r4 + k[7] * r6;
    const double radial = num / den;
    const double d_num = k[0] + 2.0 * k[1] * r2 + 3.0 * k[4] * r4;
    const double d_den = k[5] + 2.0 * k[6] * r2 + 3.0 * k[7] * r4;
    const double d_radial = (d_num * den - num * d_den) / (den * den);  // per r2
    const double p1 = k[2], p2 = k[3];
    xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
    yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
    const double cross = 2.0 * x * y * d_radial + 2.0 * p1 * x + 2.0 * p2 * y;
    d_distorted << radial + 2.0 * x * x * d_radial + 2.0 * p1 * y + 6.0 * p2 * x, cross,
        cross, radial + 2.0 * y * y * d_radial + 6.0 * p1 * y + 2.0 * p2 * x;
  }
  Eigen::Matrix2d d_pixel_d_distorted;
  d_pixel_d_distorted << camera.fx_px, camera.skew_px, 0.0, camera.fy_px;
  Eigen::Matrix<double, 2, 3> d_normalized;
  d_normalized << 1.0 / Z, 0.0, -x / Z, 0.0, 1.0 / Z, -y / Z;
  *pixel = Eigen::Vector2d(camera.fx_px * xd + camera.skew_px * yd + camera.cx_px,
                           camera.fy_px * yd + camera.cy_px);
  *d_pixel = d_pixel_d_distorted * d_distorted * d_normalized;
  return true;
}

}  // namespace dockbench

#pragma once

#include <cmath>

#include "dockbench/pose/internal/dome_port_impl.h"
#include "dockbench/pose/internal/flat_port_impl.h"

namespace dockbench {

template <typename T, typename K>
void DistortRadTan(const K* k, const T& x, const T& y, T* xd, T* yd) {
  const T r2 = x * x + y * y;
  const T r4 = r2 * r2;
  const T r6 = r4 * r2;
  const T radial = (T(1.0) + k[0] * r2 + k[1] * r4 + k[4] * r6) /
                   (T(1.0) + k[5] * r2 + k[6] * r4 + k[7] * r6);
  *xd = x * radial + T(2.0) * k[2] * x * y + k[3] * (r2 + T(2.0) * x * x);
  *yd = y * radial + k[2] * (r2 + T(2.0) * y * y) + T(2.0) * k[3] * x * y;
}

template <typename T, typename K>
void DistortFisheye(const K* k, const T& x, const T& y, T* xd, T* yd) {
  using std::atan;
  using std::sqrt;
  const T r2 = x * x + y * y;
  T scale;
  if (r2 < T(1e-20)) {
    // theta_d / r -> 1 as r -> 0; the series below is its exact limit.
    scale = T(1.0) + (k[0] - 1.0 / 3.0) * r2;
  } else {
    const T r = sqrt(r2);
    const T theta = atan(r);
    const T t2 = theta * theta;
    const T theta_d =
        theta * (T(1.0) + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
    scale = theta_d / r;
  }
  *xd = x * scale;
  *yd = y * scale;
}

template <typename T>
void DistortNormalized(const CameraModel& camera, const T& x, const T& y, T* xd, T* yd) {
  const auto& k = camera.distortion;
  switch (camera.distortion_model) {
    case DistortionModel::kNone:
      *xd = x;
      *yd = y;
      return;
    case DistortionModel::kRadTan:
      DistortRadTan(k.data(), x, y, xd, yd);
      return;
    case DistortionModel::kFisheye:
      DistortFisheye(k.data(), x, y, xd, yd);
      return;
  }
  *xd = x;
  *yd = y;
}

template <typename T>
bool ProjectPoint(const CameraModel& camera, const T* point_in_cam, T* pixel) {
  T through_port[3];
  const T* p = point_in_cam;
  if (camera.flat_port) {
    if (!internal::AirDirectionThroughPort(*camera.flat_port, point_in_cam, through_port))
      return false;
    p = through_port;
  } else if (camera.dome_port) {
    if (internal::AirDirectionThroughDome(*camera.dome_port, point_in_cam,
                                          through_port) != PortStatus::kOk)
      return false;
    p = through_port;
  }
  if (!(p[2] > T(0.0))) return false;
  const T x = p[0] / p[2];
  const T y = p[1] / p[2];
  T xd, yd;
  DistortNormalized(camera, x, y, &xd, &yd);
  pixel[0] = camera.fx_px * xd + camera.skew_px * yd + camera.cx_px;
  pixel[1] = camera.fy_px * yd + camera.cy_px;
  return true;
}

}  // namespace dockbench

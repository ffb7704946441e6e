// The calibration's parameter vector and its projection, shared by the
// bundle adjustment and the uncertainty map so both differentiate the same
// function. Layout: intrinsics (fx, fy, cx, cy) then the distortion block:
// radtan (k1, k2, p1, p2, k3) or fisheye (k1, k2, k3, k4).
#pragma once

#include "dockbench/pose/camera.h"

namespace dockbench::calib::internal {

inline int NumDistortion(DistortionModel model) {
  return model == DistortionModel::kFisheye ? 4 : 5;
}

// Pixel of a normalized point (x, y) = (X/Z, Y/Z).
template <typename T>
void ProjectNormalized(DistortionModel model, bool same_focal, const T* intrinsics,
                       const T* distortion, const T& x, const T& y, T* u, T* v) {
  T xd, yd;
  if (model == DistortionModel::kFisheye) {
    DistortFisheye(distortion, x, y, &xd, &yd);
  } else {
    const T k[8] = {distortion[0], distortion[1], distortion[2], distortion[3],
                    distortion[4], T(0),          T(0),          T(0)};
    DistortRadTan(k, x, y, &xd, &yd);
  }
  *u = intrinsics[0] * xd + intrinsics[2];
  *v = (same_focal ? intrinsics[0] : intrinsics[1]) * yd + intrinsics[3];
}

}  // namespace dockbench::calib::internal

#pragma once

#include <cmath>

namespace dockbench {

template <typename T>
void YawPitchRollRadFromRotation(const T R[9], T* yaw, T* pitch, T* roll) {
  using std::asin;
  using std::atan2;
  // R = Ry(a) Rx(b) Rz(c):  R(1,2) = -sin b,  R(0,2) = sin a cos b,
  // R(2,2) = cos a cos b,   R(1,0) = cos b sin c,  R(1,1) = cos b cos c.
  T s = -R[5];
  if (s > T(1.0)) s = T(1.0);
  if (s < T(-1.0)) s = T(-1.0);
  *pitch = asin(s);
  *yaw = atan2(R[2], R[8]);
  *roll = atan2(R[3], R[4]);
}

}  // namespace dockbench

#include "dockbench/calib/uncertainty.h"

#include <ceres/jet.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "intrinsics.h"

namespace dockbench {

UncertaintyMap ProjectionUncertaintyMap(const CameraModel& camera, const Eigen::MatrixXd& covariance,
                                        double step_px) {
  UncertaintyMap map;
  const bool fisheye = camera.distortion_model == DistortionModel::kFisheye;
  const int nd = calib_internal::NumDistortion(fisheye ? DistortionModel::kFisheye : DistortionModel::kRadTan);
  const int np = 4 + nd;
  if (camera.distortion_model == DistortionModel::kNone) {
    map.message = "the camera has no distortion model (radtan or fisheye) to take the covariance of";
    return map;
  }
  if (covariance.rows() != np || covariance.cols() != np || !covariance.allFinite()) {
    map.message = "the parameter covariance is missing or does not match the camera model";
    return map;
  }
  if (!(step_px >= 1.0) || !std::isfinite(step_px)) {
    map.message = "the grid step must be at least 1 px";
    return map;
  }
  using Jet = ceres::Jet<double, 9>;
  Jet intrinsics[4] = {Jet(camera.fx_px, 0), Jet(camera.fy_px, 1), Jet(camera.cx_px, 2), Jet(camera.cy_px, 3)};
  Jet distortion[5];
  for (int i = 0; i < nd; ++i) distortion[i] = Jet(camera.distortion[i], 4 + i);
  const DistortionModel model = fisheye ? DistortionModel::kFisheye : DistortionModel::kRadTan;
  map.step_px = step_px;
  map.cols = static_cast<int>(std::floor(camera.width_px / step_px)) + 1;
  map.rows = static_cast<int>(std::floor(camera.height_px / step_px)) + 1;
  std::vector<double> finite;
  auto sigma_at = [&](const Eigen::Vector2d& px) {
    const UndistortResult ray = Unproject(camera, px);
    if (!ray.ok) return std::nan("");
    Jet u, v;
    calib_internal::ProjectNormalized(model, false, intrinsics, distortion, Jet(ray.normalized.x()),
                                      Jet(ray.normalized.y()), &u, &v);
    Eigen::MatrixXd J(2, np);
    for (int k = 0; k < np; ++k) {
      J(0, k) = u.v[k];
      J(1, k) = v.v[k];
    }
    const Eigen::Matrix2d S = J * covariance * J.transpose();
    const double worst = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(S).eigenvalues().maxCoeff();
    return std::sqrt(std::max(0.0, worst));
  };
  for (int j = 0; j < map.rows; ++j)
    for (int i = 0; i < map.cols; ++i) {
      const double s = sigma_at(Eigen::Vector2d(i * step_px, j * step_px));
      map.sigma_px.push_back(s);
      if (std::isfinite(s)) finite.push_back(s);
    }
  if (finite.empty()) {
    map.message = "no grid pixel has a ray";
    return map;
  }
  std::sort(finite.begin(), finite.end());
  map.min_px = finite.front();
  map.max_px = finite.back();
  map.median_px = finite[finite.size() / 2];
  map.centre_px = sigma_at(Eigen::Vector2d(camera.cx_px, camera.cy_px));
  map.ok = true;
  return map;
}

}  // namespace dockbench

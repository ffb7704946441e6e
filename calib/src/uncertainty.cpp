#include "dockbench/calib/uncertainty.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "intrinsics.h"

namespace dockbench::calib {
namespace {

Eigen::Vector2d ProjectState(DistortionModel model, const Eigen::VectorXd& intrinsics,
                             const Eigen::Vector3d& q) {
  double u, v;
  internal::ProjectNormalized(model, false, intrinsics.data(), intrinsics.data() + 4,
                              q.x() / q.z(), q.y() / q.z(), &u, &v);
  return {u, v};
}

// Where view i's pose, moved to angle-axis aa and translation t, puts the
// point that its unperturbed pose sees at q_cam (a direction when at infinity).
Eigen::Vector3d Reseen(const Rigid3d& pose, const Eigen::Matrix<double, 6, 1>& p,
                       const Eigen::Vector3d& q_cam, bool at_infinity) {
  const Eigen::Matrix3d R = RotationFromAngleAxis(p.head<3>());
  if (at_infinity) return R * (pose.rotation.transpose() * q_cam);
  return R * (pose.rotation.transpose() * (q_cam - pose.translation)) + p.tail<3>();
}

}  // namespace

UncertaintyMap ProjectionUncertaintyMap(const CameraModel& camera,
                                        const std::vector<Rigid3d>& cam_from_target,
                                        const Eigen::MatrixXd& covariance,
                                        double distance_mm, double step_px) {
  UncertaintyMap map;
  if (camera.distortion_model != DistortionModel::kRadTan &&
      camera.distortion_model != DistortionModel::kFisheye) {
    map.message = "the camera has no radtan or fisheye model to take the covariance of";
    return map;
  }
  const DistortionModel model = camera.distortion_model;
  const int nd = internal::NumDistortion(model);
  const int np = 4 + nd;
  const int views = static_cast<int>(cam_from_target.size());
  const int n = np + 6 * views;
  if (cam_from_target.empty() || covariance.rows() != n || covariance.cols() != n ||
      !covariance.allFinite()) {
    map.message =
        "the covariance is missing or does not match the camera model and views";
    return map;
  }
  if (!(step_px >= 1.0) || !std::isfinite(step_px) || !(distance_mm >= 0.0) ||
      !std::isfinite(distance_mm)) {
    map.message = "the grid step must be at least 1 px and the distance >= 0";
    return map;
  }
  if ((std::floor(camera.width_px / step_px) + 1.0) *
          (std::floor(camera.height_px / step_px) + 1.0) >
      1e7) {
    map.message = "the grid has more than 1e7 points: take a larger step";
    return map;
  }
  Eigen::VectorXd intrinsics(np);
  intrinsics.head<4>() << camera.fx_px, camera.fy_px, camera.cx_px, camera.cy_px;
  for (int k = 0; k < nd; ++k) intrinsics(4 + k) = camera.distortion[k];
  std::vector<Eigen::Matrix<double, 6, 1>> pose_params(views);
  for (int i = 0; i < views; ++i) {
    pose_params[i].head<3>() = AngleAxisFromRotation(cam_from_target[i].rotation);
    pose_params[i].tail<3>() = cam_from_target[i].translation;
  }
  // Central differences, each step a thousandth of the parameter's sigma:
  // the map is a linearisation at the solution.
  Eigen::VectorXd h(n);
  for (int k = 0; k < n; ++k)
    h(k) = std::max(1e-3 * std::sqrt(std::max(covariance(k, k), 0.0)), 1e-12);
  const bool at_infinity = distance_mm <= 0.0;
  map.step_px = step_px;
  map.distance_mm = distance_mm;
  map.cols = static_cast<int>(std::floor(camera.width_px / step_px)) + 1;
  map.rows = static_cast<int>(std::floor(camera.height_px / step_px)) + 1;
  // The re-aligned point is the mean over views of Reseen(); at the solution
  // every term is q itself, so the Jacobian splits: intrinsics at q, and per
  // view d pixel / d point (at q) times d Reseen / d pose, over the number of views.
  auto sigma_at = [&](const Eigen::Vector2d& px) {
    const UndistortResult ray = Unproject(camera, px);
    if (!ray.ok) return std::nan("");
    Eigen::Vector3d q(ray.normalized.x(), ray.normalized.y(), 1.0);
    if (!at_infinity) q *= distance_mm / q.norm();
    Eigen::MatrixXd J(2, n);
    Eigen::VectorXd x = intrinsics;
    for (int k = 0; k < np; ++k) {
      x(k) = intrinsics(k) + h(k);
      const Eigen::Vector2d plus = ProjectState(model, x, q);
      x(k) = intrinsics(k) - h(k);
      const Eigen::Vector2d minus = ProjectState(model, x, q);
      x(k) = intrinsics(k);
      J.col(k) = (plus - minus) / (2.0 * h(k));
    }
    Eigen::Matrix<double, 2, 3> D;
    const double dq = 1e-6 * q.norm();
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e(a) = dq;
      D.col(a) = (ProjectState(model, intrinsics, q + e) -
                  ProjectState(model, intrinsics, q - e)) /
                 (2.0 * dq);
    }
    for (int i = 0; i < views; ++i) {
      Eigen::Matrix<double, 6, 1> p = pose_params[i];
      for (int k = 0; k < 6; ++k) {
        const double hk = h(np + 6 * i + k);
        p(k) = pose_params[i](k) + hk;
        const Eigen::Vector3d plus = Reseen(cam_from_target[i], p, q, at_infinity);
        p(k) = pose_params[i](k) - hk;
        const Eigen::Vector3d minus = Reseen(cam_from_target[i], p, q, at_infinity);
        p(k) = pose_params[i](k);
        J.col(np + 6 * i + k) = D * (plus - minus) / (2.0 * hk * views);
      }
    }
    const Eigen::Matrix2d S = J * covariance * J.transpose();
    return std::sqrt(std::max(
        0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(S).eigenvalues().maxCoeff()));
  };
  std::vector<double> finite;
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

}  // namespace dockbench::calib

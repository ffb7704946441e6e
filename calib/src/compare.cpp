#include "dockbench/calib/compare.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <cmath>

#include "dockbench/pose/rigid3.h"

namespace dockbench::calib {
namespace {

// Pixel of A's ray rotated by the angle-axis into B, minus A's pixel.
struct AlignedResidual {
  const CameraModel* b;
  Eigen::Vector3d ray;
  Eigen::Vector2d pixel;
  template <typename T>
  bool operator()(const T* aa, T* residual) const {
    const T r[3] = {T(ray.x()), T(ray.y()), T(ray.z())};
    T x[3], px[2];
    ceres::AngleAxisRotatePoint(aa, r, x);
    if (!ProjectPoint(*b, x, px)) {
      residual[0] = residual[1] = T(1e6);
      return true;
    }
    residual[0] = px[0] - pixel.x();
    residual[1] = px[1] - pixel.y();
    return true;
  }
};

ProjectionDifference Compare(const CameraModel& a, const CameraModel& b, double step_px,
                             const Eigen::Matrix3d& b_from_a) {
  ProjectionDifference d;
  if (a.HasPort() || b.HasPort()) {
    // A camera behind a port is not central: its pixels map to
    // different points at different ranges, so there is no one mapping to
    // compare (compare its best pinhole, calib-water --predict).
    d.message =
        "a camera behind a port is not central; compare its pinhole approximation "
        "(calib-water --predict)";
    return d;
  }
  if (a.width_px != b.width_px || a.height_px != b.height_px) {
    d.message = "image sizes differ (" + std::to_string(a.width_px) + " x " +
                std::to_string(a.height_px) + " vs " + std::to_string(b.width_px) +
                " x " + std::to_string(b.height_px) + ")";
    return d;
  }
  if (!(step_px > 0.0) || !std::isfinite(step_px)) {
    d.message = "grid step must be positive";
    return d;
  }
  const double points = (std::floor(a.height_px / step_px) + 1.0) *
                        (std::floor(a.width_px / step_px) + 1.0);
  if (points > kMaxCompareGridPoints) {
    d.message = "a grid step of " + std::to_string(step_px) + " px gives " +
                std::to_string(points) + " points, more than " +
                std::to_string(static_cast<long long>(kMaxCompareGridPoints)) +
                " (take a larger --step)";
    return d;
  }
  double sum = 0.0, sum_sq = 0.0;
  for (double v = 0.0; v <= a.height_px; v += step_px)
    for (double u = 0.0; u <= a.width_px; u += step_px) {
      ++d.grid_points;
      const UndistortResult ray = Unproject(a, {u, v});
      if (!ray.ok) continue;
      const auto px = Project(
          b, b_from_a * Eigen::Vector3d(ray.normalized.x(), ray.normalized.y(), 1.0));
      if (!px || !px->allFinite()) continue;
      const double e = (*px - Eigen::Vector2d(u, v)).norm();
      ++d.compared;
      sum += e;
      sum_sq += e * e;
      if (e > d.max_px) {
        d.max_px = e;
        d.max_at_u_px = u;
        d.max_at_v_px = v;
      }
    }
  if (d.compared == 0) {
    d.message = "no grid pixel could be mapped through both models";
    return d;
  }
  d.mean_px = sum / d.compared;
  d.rms_px = std::sqrt(sum_sq / d.compared);
  return d;
}

}  // namespace

ProjectionDifference CompareProjections(const CameraModel& a, const CameraModel& b,
                                        double step_px) {
  return Compare(a, b, step_px, Eigen::Matrix3d::Identity());
}

ProjectionDifference CompareProjectionsAligned(const CameraModel& a, const CameraModel& b,
                                               double step_px, double* rotation_deg) {
  const ProjectionDifference plain = Compare(a, b, step_px, Eigen::Matrix3d::Identity());
  if (plain.compared == 0) return plain;
  double aa[3] = {0.0, 0.0, 0.0};
  ceres::Problem problem;
  for (double v = 0.0; v <= a.height_px; v += step_px)
    for (double u = 0.0; u <= a.width_px; u += step_px) {
      const UndistortResult ray = Unproject(a, {u, v});
      if (!ray.ok) continue;
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<AlignedResidual, 2, 3>(new AlignedResidual{
              &b, Eigen::Vector3d(ray.normalized.x(), ray.normalized.y(), 1.0), {u, v}}),
          nullptr, aa);
    }
  ceres::Solver::Options so;
  // Ceres's default tolerances (not solver_tolerances.h): three rotation
  // parameters that only align two projections for a comparison, not a
  // result anything downstream refines from.
  so.linear_solver_type = ceres::DENSE_QR;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  const Eigen::Vector3d w(aa[0], aa[1], aa[2]);
  if (rotation_deg) *rotation_deg = w.norm() * 180.0 / M_PI;
  return Compare(a, b, step_px, RotationFromAngleAxis(w));
}

}  // namespace dockbench::calib

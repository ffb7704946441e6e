#include "dockbench/calib/compare.h"

#include <cmath>

namespace dockbench {

ProjectionDifference CompareProjections(const CameraModel& a, const CameraModel& b, double step_px) {
  ProjectionDifference d;
  if (a.width_px != b.width_px || a.height_px != b.height_px) {
    d.message = "image sizes differ (" + std::to_string(a.width_px) + " x " + std::to_string(a.height_px) +
                " vs " + std::to_string(b.width_px) + " x " + std::to_string(b.height_px) + ")";
    return d;
  }
  if (!(step_px > 0.0)) {
    d.message = "grid step must be positive";
    return d;
  }
  double sum = 0.0, sum_sq = 0.0;
  for (double v = 0.0; v <= a.height_px; v += step_px)
    for (double u = 0.0; u <= a.width_px; u += step_px) {
      ++d.grid_points;
      const UndistortResult ray = Unproject(a, {u, v});
      if (!ray.ok) continue;
      const auto px = Project(b, Eigen::Vector3d(ray.normalized.x(), ray.normalized.y(), 1.0));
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

}  // namespace dockbench

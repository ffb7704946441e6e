#include "dockbench/pose/camera.h"

#include <ceres/jet.h>

#include <Eigen/LU>
#include <cmath>
#include <sstream>

#include "dockbench/pose/image_limits.h"

namespace dockbench {

const char* DistortionModelName(DistortionModel model) {
  switch (model) {
    case DistortionModel::kNone:
      return "none";
    case DistortionModel::kRadTan:
      return "radtan";
    case DistortionModel::kFisheye:
      return "fisheye";
  }
  return "unknown";
}

double CameraModel::WaterIndex() const {
  if (flat_port) return flat_port->water_index;
  if (dome_port) return dome_port->water_index;
  return 1.0;
}

bool CameraModel::Validate(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (width_px <= 0 || height_px <= 0)
    return fail("image_width/image_height must be positive");
  for (double v : {fx_px, fy_px, cx_px, cy_px, skew_px}) {
    if (!std::isfinite(v)) return fail("camera_matrix has a non-finite entry");
  }
  if (!(fx_px > 0.0) || !(fy_px > 0.0))
    return fail("focal lengths fx, fy must be positive");
  if (flat_port) {
    std::string why;
    if (!flat_port->Validate(&why)) return fail(why);
  }
  if (dome_port) {
    std::string why;
    if (flat_port)
      return fail("flat_port and dome_port: a camera looks through one port, not two");
    if (!dome_port->Validate(&why)) return fail(why);
  }
  // Beyond these no real camera exists and squares start to lose all digits.
  if (width_px > kMaxImageSidePx || height_px > kMaxImageSidePx)
    return fail("image_width/image_height above " + std::to_string(kMaxImageSidePx) +
                " px");
  if (static_cast<std::int64_t>(width_px) * height_px > kMaxImagePixels)
    return fail("image_width x image_height above " +
                std::to_string(kMaxImagePixels / 1000000) +
                " megapixels (the largest image dockbench reads)");
  if (fx_px > 1e7 || fy_px > 1e7) return fail("focal lengths above 1e7 px");
  // Below a pixel every projection is a rounding error (4.9e-324 made NaN poses).
  if (fx_px < 1.0 || fy_px < 1.0) return fail("focal lengths below 1 px");
  if (std::abs(cx_px) > 1e6 || std::abs(cy_px) > 1e6 || std::abs(skew_px) > 1e7)
    return fail("principal point or skew beyond 1e6 px");
  for (double v : distortion)
    if (std::abs(v) > 1e4) return fail("distortion_coefficients: magnitude above 1e4");
  for (double v : distortion) {
    if (!std::isfinite(v)) return fail("distortion_coefficients has a non-finite entry");
  }
  switch (distortion_model) {
    case DistortionModel::kNone:
      for (double v : distortion)
        if (v != 0.0) return fail("distortion model 'none' with non-zero coefficients");
      break;
    case DistortionModel::kRadTan:
      if (num_distortion < 0 || num_distortion > 8)
        return fail("radtan takes 0 to 8 distortion coefficients");
      break;
    case DistortionModel::kFisheye:
      if (num_distortion != 4)
        return fail("fisheye takes exactly 4 distortion coefficients");
      break;
  }
  return true;
}

bool CameraModel::InImage(const Eigen::Vector2d& pixel) const {
  return pixel.x() >= 0.0 && pixel.y() >= 0.0 && pixel.x() <= width_px &&
         pixel.y() <= height_px;
}

CameraModel MakePinholeCamera(double focal_px, int width_px, int height_px) {
  CameraModel camera;
  camera.name = "pinhole";
  camera.width_px = width_px;
  camera.height_px = height_px;
  camera.fx_px = camera.fy_px = focal_px;
  camera.cx_px = 0.5 * width_px;
  camera.cy_px = 0.5 * height_px;
  camera.distortion_model = DistortionModel::kNone;
  return camera;
}

std::optional<Eigen::Vector2d> Project(const CameraModel& camera,
                                       const Eigen::Vector3d& point_in_cam) {
  Eigen::Vector2d pixel;
  if (!ProjectPoint(camera, point_in_cam.data(), pixel.data())) return std::nullopt;
  return pixel;
}

PortRay BackProjectWaterRay(const CameraModel& camera, const Eigen::Vector2d& pixel) {
  PortRay ray;
  const UndistortResult u = Unproject(camera, pixel);
  if (!u.ok) {
    ray.status = PortStatus::kNoConvergence;
    return ray;
  }
  const Eigen::Vector3d air(u.normalized.x(), u.normalized.y(), 1.0);
  if (camera.flat_port) return RefractThroughPort(*camera.flat_port, air);
  if (camera.dome_port) return RefractThroughDome(*camera.dome_port, air);
  ray.direction = air.normalized();
  ray.status = PortStatus::kOk;
  return ray;
}

UndistortResult Unproject(const CameraModel& camera, const Eigen::Vector2d& pixel,
                          double max_residual_px, int max_iterations) {
  UndistortResult result;
  if (!pixel.allFinite()) {
    result.message = "pixel is not finite";
    return result;
  }
  // Distorted normalized point from the pixel (exact inverse of the affine part).
  const double yd = (pixel.y() - camera.cy_px) / camera.fy_px;
  const double xd = (pixel.x() - camera.cx_px - camera.skew_px * yd) / camera.fx_px;
  const Eigen::Vector2d target(xd, yd);
  if (camera.distortion_model == DistortionModel::kNone) {
    result.ok = true;
    result.normalized = target;
    return result;
  }
  using Jet = ceres::Jet<double, 2>;
  Eigen::Vector2d x = target;
  Eigen::Matrix2d jacobian = Eigen::Matrix2d::Identity();
  const double focal = std::max(camera.fx_px, camera.fy_px);
  for (int it = 0; it < max_iterations; ++it) {
    Jet jx(x.x(), 0), jy(x.y(), 1), jxd, jyd;
    DistortNormalized(camera, jx, jy, &jxd, &jyd);
    const Eigen::Vector2d f(jxd.a - target.x(), jyd.a - target.y());
    jacobian << jxd.v[0], jxd.v[1], jyd.v[0], jyd.v[1];
    result.iterations = it + 1;
    result.residual_px = focal * f.norm();
    if (!std::isfinite(result.residual_px)) break;
    if (result.residual_px < 1e-3 * max_residual_px) break;
    const double det = jacobian.determinant();
    if (!(std::abs(det) > 1e-12)) break;
    Eigen::Vector2d step = jacobian.inverse() * f;
    // Damp steps that would jump far: the distortion polynomials blow up there.
    const double max_step = 0.5 * (1.0 + x.norm());
    if (step.norm() > max_step) step *= max_step / step.norm();
    x -= step;
  }
  if (!(result.residual_px <= max_residual_px) || !x.allFinite()) {
    std::ostringstream msg;
    msg << "undistortion did not converge (residual " << result.residual_px
        << " px after " << result.iterations << " iterations)";
    result.message = msg.str();
    return result;
  }
  if (!(jacobian.determinant() > 0.0)) {
    result.message = "pixel maps outside the distortion model's valid (monotonic) region";
    return result;
  }
  result.ok = true;
  result.normalized = x;
  return result;
}

}  // namespace dockbench

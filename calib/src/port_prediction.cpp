#include "dockbench/calib/port_prediction.h"

#include <ceres/ceres.h>

#include <array>
#include <cmath>

#include "dockbench/pose/estimate.h"
#include "dockbench/pose/solver_tolerances.h"
#include "dockbench/pose/synthetic.h"
#include "intrinsics.h"

namespace dockbench::calib {
namespace {

// Pixel residual of a water point under a central radtan camera at the origin.
struct PinholeResidual {
  Eigen::Vector3d point;
  Eigen::Vector2d pixel;
  template <typename T>
  bool operator()(const T* intrinsics, const T* distortion, T* residual) const {
    T u, v;
    internal::ProjectNormalized(DistortionModel::kRadTan, false, intrinsics, distortion,
                                T(point.x() / point.z()), T(point.y() / point.z()), &u,
                                &v);
    residual[0] = u - pixel.x();
    residual[1] = v - pixel.y();
    return true;
  }
};

// The rays in the water of a grid of pixels, those the port lets through.
std::vector<std::pair<Eigen::Vector2d, PortRay>> GridRays(const CameraModel& port_camera,
                                                          double step_px) {
  std::vector<std::pair<Eigen::Vector2d, PortRay>> out;
  for (double v = 0.0; v <= port_camera.height_px; v += step_px)
    for (double u = 0.0; u <= port_camera.width_px; u += step_px) {
      const PortRay ray = BackProjectWaterRay(port_camera, {u, v});
      if (ray.ok()) out.push_back({Eigen::Vector2d(u, v), ray});
    }
  return out;
}

std::vector<double> Ranges(const EquivalentPinholeOptions& o) {
  std::vector<double> out;
  for (int i = 0; i < o.ranges; ++i)
    out.push_back(o.ranges == 1
                      ? o.min_range_mm
                      : o.min_range_mm * std::pow(o.max_range_mm / o.min_range_mm,
                                                  i / (o.ranges - 1.0)));
  return out;
}

// By how much the port shrinks angles at the image centre: the water index
// behind a flat port; a dome keeps them (exactly so when centred).
double AngleScale(const CameraModel& port_camera) {
  return port_camera.flat_port ? port_camera.flat_port->water_index : 1.0;
}

}  // namespace

bool EquivalentPinholeOptions::Validate(std::string* error) const {
  std::string why;
  if (!(min_range_mm > 0.0) || !(max_range_mm >= min_range_mm) ||
      !std::isfinite(max_range_mm))
    why = "ranges: 0 < min_range_mm <= max_range_mm";
  else if (ranges < 1 || ranges > 100)
    why = "ranges: 1 to 100";
  else if (!(grid_step_px >= 1.0))
    why = "grid_step_px: at least 1";
  if (!why.empty() && error) *error = why;
  return why.empty();
}

CameraModel ScaledFocalPinhole(const CameraModel& in_air, double water_index) {
  CameraModel c = in_air;
  c.flat_port.reset();
  c.dome_port.reset();
  c.fx_px *= water_index;
  c.fy_px *= water_index;
  c.name = "in-air x " + std::to_string(water_index);
  return c;
}

EquivalentPinhole FitEquivalentPinhole(const CameraModel& port_camera,
                                       const EquivalentPinholeOptions& options) {
  EquivalentPinhole out;
  std::string why;
  if (!options.Validate(&why)) {
    out.message = why;
    return out;
  }
  if (!port_camera.HasPort()) {
    out.message = "the camera has no port (flat_port or dome_port) to predict from";
    return out;
  }
  if (!port_camera.Validate(&why)) {
    out.message = why;
    return out;
  }
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector2d>> samples;
  const std::vector<double> ranges = Ranges(options);
  for (const auto& [pixel, ray] : GridRays(port_camera, options.grid_step_px))
    for (double r : ranges) samples.push_back({ray.origin_mm + r * ray.direction, pixel});
  if (samples.size() < 20) {
    out.message = "too few pixels have a ray through the port";
    return out;
  }
  const double n = AngleScale(port_camera);
  std::array<double, 4> intrinsics = {port_camera.fx_px * n, port_camera.fy_px * n,
                                      port_camera.cx_px, port_camera.cy_px};
  std::array<double, 5> distortion{};
  if (port_camera.distortion_model == DistortionModel::kRadTan)
    for (int i = 0; i < 5; ++i) distortion[i] = port_camera.distortion[i];
  ceres::Problem problem;
  for (const auto& [X, px] : samples)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PinholeResidual, 2, 4, 5>(
                                 new PinholeResidual{X, px}),
                             nullptr, intrinsics.data(), distortion.data());
  if (options.fix_k3) {
    distortion[4] = 0.0;
    problem.SetManifold(distortion.data(), new ceres::SubsetManifold(5, {4}));
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 200;
  ApplyTolerances(kCalibrationTolerances, &so);
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    out.message = "Ceres: " + summary.message;
    return out;
  }
  CameraModel& c = out.pinhole;
  c.name = "equivalent pinhole";
  c.width_px = port_camera.width_px;
  c.height_px = port_camera.height_px;
  c.fx_px = intrinsics[0];
  c.fy_px = intrinsics[1];
  c.cx_px = intrinsics[2];
  c.cy_px = intrinsics[3];
  c.distortion_model = DistortionModel::kRadTan;
  c.num_distortion = 5;
  for (int i = 0; i < 5; ++i) c.distortion[i] = distortion[i];
  if (!c.Validate(&why)) {
    out.message = "the fitted pinhole is not a valid camera: " + why;
    return out;
  }
  double sq = 0.0;
  for (const auto& [X, px] : samples) sq += (*Project(c, X) - px).squaredNorm();
  out.rms_px = std::sqrt(sq / samples.size());
  out.ok = true;
  return out;
}

std::vector<RangeError> PinholeErrorByRange(
    const CameraModel& port_camera, const CameraModel& pinhole,
    const std::vector<double>& ranges_mm,
    const std::vector<Eigen::Vector3d>& landmarks_mm, double step_px) {
  std::vector<RangeError> out;
  PoseEstimatorOptions pose_options;
  pose_options.consistency_gate_sigmas = 0.0;  // the pinhole's error is what is measured
  pose_options.compute_covariance = false;
  const double half_fov_x =
      std::atan(0.5 * port_camera.width_px / port_camera.fx_px) / AngleScale(port_camera);
  const auto rays = GridRays(port_camera, step_px);  // the same at every range
  for (double range : ranges_mm) {
    RangeError e;
    e.range_mm = range;
    double sq = 0.0;
    int n = 0;
    for (const auto& [pixel, ray] : rays) {
      const auto px = Project(pinhole, ray.origin_mm + range * ray.direction);
      if (!px) continue;
      const double d = (*px - pixel).norm();
      sq += d * d;
      ++n;
      e.max_px = std::max(e.max_px, d);
    }
    e.rms_px = n > 0 ? std::sqrt(sq / n) : std::nan("");
    if (landmarks_mm.size() < 4) {
      e.position_error_mm = e.position_error_percent = e.rotation_error_deg =
          std::nan("");
      out.push_back(e);
      continue;
    }
    // Head-on on the axis, and off-axis at a third of the half field of
    // view with the station turned by 20 deg.
    const double off = range * std::tan(half_fov_x / 3.0);
    int posed = 0;
    for (const auto& [angles, t] :
         std::vector<std::pair<YawPitchRollDeg, Eigen::Vector3d>>{
             {{0.0, 0.0, 0.0}, {0.0, 0.0, range}},
             {{20.0, -5.0, 3.0}, {off, 0.3 * off, range}}}) {
      const Rigid3d truth = MakeCamFromStation(angles, t);
      std::vector<Eigen::Vector2d> pixels;
      bool visible = true;
      for (const auto& p : landmarks_mm) {
        const auto px = Project(port_camera, truth * p);
        visible = visible && px && port_camera.InImage(*px);
        if (px) pixels.push_back(*px);
      }
      if (!visible) continue;
      const PoseEstimate est = EstimatePose(pinhole, landmarks_mm, pixels, pose_options);
      if (!est.ok()) {
        e.position_error_mm = e.position_error_percent = e.rotation_error_deg =
            std::nan("");
        break;
      }
      ++posed;
      const Rigid3d& got = est.best().cam_from_station;
      const double dp = (got.translation - truth.translation).norm();
      const double dr =
          Eigen::AngleAxisd(got.rotation * truth.rotation.transpose()).angle() * 180.0 /
          M_PI;
      e.position_error_mm = std::max(e.position_error_mm, dp);
      e.position_error_percent = std::max(e.position_error_percent, 100.0 * dp / range);
      e.rotation_error_deg = std::max(e.rotation_error_deg, dr);
    }
    if (posed == 0)
      e.position_error_mm = e.position_error_percent = e.rotation_error_deg =
          std::nan("");
    out.push_back(e);
  }
  return out;
}

}  // namespace dockbench::calib

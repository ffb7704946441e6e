#include "dockbench/calib/refractive.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <array>
#include <cmath>

#include "dockbench/calib/calibrate.h"
#include "cross_validation.h"
#include "dockbench/pose/estimate.h"

namespace dockbench {
namespace {

// Port parameters: distance_mm, tilt_x_deg, tilt_y_deg, water_index.
FlatPort PortFrom(const FlatPort& base, const double* port) {
  FlatPort p = base;
  p.distance_mm = port[0];
  p.tilt_x_deg = port[1];
  p.tilt_y_deg = port[2];
  p.water_index = port[3];
  return p;
}

// Pixel residual of one corner seen through the port. Numeric derivatives:
// the refraction point is the root of an equation, and central differences
// of the exact projection are accurate to about 1e-8 here.
struct PortCornerResidual {
  const CameraModel* in_air;
  FlatPort base;
  Eigen::Vector3d object;
  Eigen::Vector2d observed;

  bool operator()(const double* port, const double* pose, double* residual) const {
    CameraModel camera = *in_air;
    camera.flat_port = PortFrom(base, port);
    double x[3];
    const double p[3] = {object.x(), object.y(), object.z()};
    ceres::AngleAxisRotatePoint(pose, p, x);
    for (int i = 0; i < 3; ++i) x[i] += pose[3 + i];
    double pixel[2];
    if (!ProjectPoint(camera, x, pixel)) {
      residual[0] = residual[1] = 1e6;  // flat and large: the trust region backs off
      return true;
    }
    residual[0] = pixel[0] - observed.x();
    residual[1] = pixel[1] - observed.y();
    return true;
  }
};

RefractiveResult Fail(PoseStatus s, const std::string& why) {
  RefractiveResult r;
  r.status = s;
  r.message = why;
  return r;
}

}  // namespace

bool RefractiveOptions::Validate(std::string* error) const {
  std::string why;
  if (!initial_port.Validate(&why)) {
  } else if (max_iterations < 1) {
    why = "max_iterations: must be at least 1";
  } else if (!(huber_px >= 0.0) || !std::isfinite(huber_px)) {
    why = "huber_px: must be >= 0";
  }
  if (!why.empty() && error) *error = why;
  return why.empty();
}

RefractiveResult CalibrateFlatPort(const CameraModel& in_air, const std::vector<CalibrationView>& views,
                                   const RefractiveOptions& options) {
  std::string why;
  if (!options.Validate(&why)) return Fail(PoseStatus::kInvalidOptions, why);
  if (!in_air.Validate(&why)) return Fail(PoseStatus::kInvalidInput, "in-air camera: " + why);
  if (in_air.flat_port)
    return Fail(PoseStatus::kInvalidInput, "in-air camera: already has a flat_port; give the in-air calibration");
  if (views.size() < 3)
    return Fail(PoseStatus::kTooFewPoints, "the refractive model needs at least 3 in-water views, got " +
                                               std::to_string(views.size()));
  CameraModel start = in_air;
  start.flat_port = options.initial_port;
  std::array<double, 4> port = {options.initial_port.distance_mm, options.initial_port.tilt_x_deg,
                                options.initial_port.tilt_y_deg, options.initial_port.water_index};
  std::vector<std::array<double, 6>> poses(views.size());
  PoseEstimatorOptions pose_options;
  pose_options.consistency_gate_sigmas = 0.0;  // a start for the refractive solve
  pose_options.compute_covariance = false;
  for (std::size_t v = 0; v < views.size(); ++v) {
    if (views[v].object_points_mm.size() < 4 || views[v].object_points_mm.size() != views[v].image_points_px.size())
      return Fail(PoseStatus::kInvalidInput, "view '" + views[v].name + "': needs at least 4 corners");
    // Each view's start: posed through the initial port by the pose tools.
    const PoseEstimate e = EstimatePose(start, views[v].object_points_mm, views[v].image_points_px, pose_options);
    if (!e.ok()) return Fail(e.status, "view '" + views[v].name + "': no start pose through the port: " + e.message);
    const Eigen::Vector3d aa = AngleAxisFromRotation(e.best().cam_from_station.rotation);
    for (int i = 0; i < 3; ++i) {
      poses[v][i] = aa[i];
      poses[v][3 + i] = e.best().cam_from_station.translation[i];
    }
  }
  ceres::Problem problem;
  int residuals = 0;
  for (std::size_t v = 0; v < views.size(); ++v)
    for (std::size_t i = 0; i < views[v].object_points_mm.size(); ++i) {
      auto* f = new PortCornerResidual{&in_air, options.initial_port, views[v].object_points_mm[i],
                                       views[v].image_points_px[i]};
      problem.AddResidualBlock(new ceres::NumericDiffCostFunction<PortCornerResidual, ceres::CENTRAL, 2, 4, 6>(f),
                               options.huber_px > 0.0 ? new ceres::HuberLoss(options.huber_px) : nullptr,
                               port.data(), poses[v].data());
      residuals += 2;
    }
  std::vector<int> held;
  if (!options.estimate_distance) held.push_back(0);
  if (!options.estimate_tilt) {
    held.push_back(1);
    held.push_back(2);
  }
  if (!options.estimate_water_index) held.push_back(3);
  if (held.size() == 4)
    problem.SetParameterBlockConstant(port.data());
  else if (!held.empty())
    problem.SetManifold(port.data(), new ceres::SubsetManifold(4, held));
  // Keep the solver inside the physical range (Validate's).
  problem.SetParameterLowerBound(port.data(), 0, 1e-3);
  problem.SetParameterUpperBound(port.data(), 0, 1e5);
  for (int k : {1, 2}) {
    problem.SetParameterLowerBound(port.data(), k, -59.0);
    problem.SetParameterUpperBound(port.data(), k, 59.0);
  }
  problem.SetParameterLowerBound(port.data(), 3, 1.29);
  problem.SetParameterUpperBound(port.data(), 3, 1.40);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  RefractiveResult r;
  r.iterations = static_cast<int>(summary.iterations.size());
  r.termination = summary.message;
  if (!summary.IsSolutionUsable()) return Fail(PoseStatus::kNoSolution, "Ceres: " + summary.message);
  r.camera = in_air;
  r.camera.flat_port = PortFrom(options.initial_port, port.data());
  if (!r.camera.Validate(&why)) return Fail(PoseStatus::kNoSolution, "port estimate left the physical range: " + why);
  double total_sq = 0.0;
  int total = 0;
  for (std::size_t v = 0; v < views.size(); ++v) {
    Rigid3d pose;
    pose.rotation = RotationFromAngleAxis(Eigen::Vector3d(poses[v][0], poses[v][1], poses[v][2]));
    pose.translation = Eigen::Vector3d(poses[v][3], poses[v][4], poses[v][5]);
    r.cam_from_target.push_back(pose);
    double sq = 0.0;
    for (std::size_t i = 0; i < views[v].object_points_mm.size(); ++i) {
      const auto px = Project(r.camera, pose * views[v].object_points_mm[i]);
      if (!px) return Fail(PoseStatus::kNoSolution, "view '" + views[v].name + "': a corner is not in the water");
      sq += (*px - views[v].image_points_px[i]).squaredNorm();
    }
    r.per_view_rms_px.push_back(std::sqrt(sq / views[v].object_points_mm.size()));
    total_sq += sq;
    total += static_cast<int>(views[v].object_points_mm.size());
  }
  r.rms_px = std::sqrt(total_sq / total);
  r.parameter_names = {"distance_mm", "tilt_x_deg", "tilt_y_deg", "water_index"};
  const int free_params = 4 - static_cast<int>(held.size()) + 6 * static_cast<int>(views.size());
  if (held.size() < 4 && residuals > free_params) {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;
    ceres::Covariance covariance(co);
    const std::vector<std::pair<const double*, const double*>> block = {{port.data(), port.data()}};
    if (covariance.Compute(block, &problem)) {
      double c[16];
      covariance.GetCovarianceBlock(port.data(), port.data(), c);
      const double s2 = total_sq / (residuals - free_params);
      for (int i = 0; i < 4; ++i) r.parameter_sigma.push_back(std::sqrt(std::max(0.0, c[5 * i] * s2)));
    }
  }
  r.status = PoseStatus::kOk;
  return r;
}

CrossValidation CrossValidateFlatPort(const CameraModel& in_air, const std::vector<CalibrationView>& views,
                                      const RefractiveOptions& options, int folds) {
  return calib_internal::CrossValidateViews(views, folds, [&](const std::vector<CalibrationView>& train) {
    const RefractiveResult r = CalibrateFlatPort(in_air, train, options);
    calib_internal::FoldFit fit{r.ok(), r.message, r.camera, r.rms_px, 0};
    for (const auto& v : train) fit.points += static_cast<long>(v.object_points_mm.size());
    return fit;
  });
}

}  // namespace dockbench

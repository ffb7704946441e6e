#include "dockbench/calib/refractive.h"

#include <ceres/ceres.h>
#include <ceres/normal_prior.h>
#include <ceres/rotation.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>

#include "cross_validation.h"
#include "dockbench/calib/calibrate.h"
#include "dockbench/pose/ceres_termination.h"
#include "dockbench/pose/estimate.h"
#include "dockbench/pose/solver_tolerances.h"

namespace dockbench::calib {
namespace {

// A port model's free parameters: their start, names, bounds (the physical
// range Validate checks), which are held, and how they set the port of a
// camera. One Ceres problem serves the flat and the dome port.
template <int N>
struct PortParameters {
  std::array<double, N> values{};
  std::array<const char*, N> names{};
  std::array<std::pair<double, double>, N> bounds{};
  std::vector<int> held;
  // A Gaussian prior on a parameter (its start, this 1-sigma; 0: none),
  // weighted as if its residual were a corner's of scale prior_scale_px.
  std::array<double, N> prior_sigma{};
  double prior_scale_px = 0.0;
  void (*apply)(const PortParameters& self, const double* values,
                CameraModel* camera) = nullptr;
  FlatPort flat_base;  // the fixed rest of the port
  DomePort dome_base;
};

// Pixel residual of one corner seen through the port. The pose part of the
// Jacobian comes from Jets through the templated projection (the port's
// root solves carry the implicit-function derivative for the point); the
// port parameters are numeric (central differences of the exact
// projection, accurate to about 1e-8 here), and only the free ones: each
// difference is two projections with their own root solves.
template <int N>
class PortCornerCost final : public ceres::SizedCostFunction<2, N, 6> {
 public:
  PortCornerCost(const CameraModel* in_air, const PortParameters<N>* model,
                 const std::array<bool, N>* held, const Eigen::Vector3d& object,
                 const Eigen::Vector2d& observed)
      : in_air_(in_air),
        model_(model),
        held_(held),
        object_(object),
        observed_(observed) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* port = parameters[0];
    const double* pose = parameters[1];
    CameraModel camera = *in_air_;
    model_->apply(*model_, port, &camera);
    using Jet = ceres::Jet<double, 6>;
    Jet pose_jet[6];
    for (int i = 0; i < 6; ++i) pose_jet[i] = Jet(pose[i], i);
    const Jet object[3] = {Jet(object_.x()), Jet(object_.y()), Jet(object_.z())};
    Jet x[3];
    ceres::AngleAxisRotatePoint(pose_jet, object, x);
    for (int i = 0; i < 3; ++i) x[i] += pose_jet[3 + i];
    Jet pixel[2];
    if (!ProjectPoint(camera, x, pixel)) {
      // Flat and large: the trust region backs off.
      residuals[0] = residuals[1] = 1e6;
      if (jacobians)
        for (int b = 0; b < 2; ++b)
          if (jacobians[b])
            std::fill(jacobians[b], jacobians[b] + 2 * (b == 0 ? N : 6), 0.0);
      return true;
    }
    residuals[0] = pixel[0].a - observed_.x();
    residuals[1] = pixel[1].a - observed_.y();
    if (!jacobians) return true;
    if (jacobians[1])
      for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 6; ++c) jacobians[1][6 * r + c] = pixel[r].v[c];
    if (jacobians[0]) {
      const double point[3] = {x[0].a, x[1].a, x[2].a};
      std::array<double, N> shifted;
      std::copy(port, port + N, shifted.begin());
      for (int k = 0; k < N; ++k) {
        jacobians[0][k] = jacobians[0][N + k] = 0.0;
        if ((*held_)[k]) continue;
        const double h = 1e-6 * std::max(1.0, std::abs(port[k]));
        double plus[2], minus[2];
        CameraModel c = *in_air_;
        shifted[k] = port[k] + h;
        model_->apply(*model_, shifted.data(), &c);
        const bool ok_plus = ProjectPoint(c, point, plus);
        shifted[k] = port[k] - h;
        model_->apply(*model_, shifted.data(), &c);
        const bool ok_minus = ProjectPoint(c, point, minus);
        shifted[k] = port[k];
        if (!ok_plus || !ok_minus) continue;
        jacobians[0][k] = (plus[0] - minus[0]) / (2.0 * h);
        jacobians[0][N + k] = (plus[1] - minus[1]) / (2.0 * h);
      }
    }
    return true;
  }

 private:
  const CameraModel* in_air_;
  const PortParameters<N>* model_;
  const std::array<bool, N>* held_;
  Eigen::Vector3d object_;
  Eigen::Vector2d observed_;
};

RefractiveResult Fail(CalibrationStatus s, const std::string& why) {
  RefractiveResult r;
  r.status = s;
  r.message = why;
  return r;
}

// Flat port parameters: distance_mm, tilt_x_deg, tilt_y_deg, water_index.
void ApplyFlat(const PortParameters<4>& m, const double* v, CameraModel* camera) {
  FlatPort p = m.flat_base;
  p.distance_mm = v[0];
  p.tilt_x_deg = v[1];
  p.tilt_y_deg = v[2];
  p.water_index = v[3];
  camera->flat_port = p;
}

// Dome port parameters: the camera offset (x, y, z mm), inner and outer
// radius (mm), water_index.
void ApplyDome(const PortParameters<6>& m, const double* v, CameraModel* camera) {
  DomePort d = m.dome_base;
  d.camera_offset_mm = Eigen::Vector3d(v[0], v[1], v[2]);
  d.inner_radius_mm = v[3];
  d.outer_radius_mm = v[4];
  d.water_index = v[5];
  camera->dome_port = d;
}

template <int N>
RefractiveResult SolvePort(const CameraModel& in_air,
                           const std::vector<CalibrationView>& views,
                           PortParameters<N> model, double huber_px, int max_iterations) {
  std::string why;
  if (!in_air.Validate(&why))
    return Fail(CalibrationStatus::kInvalidInput, "in-air camera: " + why);
  if (in_air.HasPort())
    return Fail(CalibrationStatus::kInvalidInput,
                "in-air camera: already has a port; give the in-air calibration");
  if (views.size() < 3)
    return Fail(CalibrationStatus::kTooFewViews,
                "the refractive model needs at least 3 in-water views, got " +
                    std::to_string(views.size()));
  CameraModel start = in_air;
  model.apply(model, model.values.data(), &start);
  std::vector<std::array<double, 6>> poses(views.size());
  PoseEstimatorOptions pose_options;
  pose_options.consistency_gate_sigmas = 0.0;  // a start for the refractive solve
  pose_options.compute_covariance = false;
  for (std::size_t v = 0; v < views.size(); ++v) {
    if (views[v].object_points_mm.size() < 4 ||
        views[v].object_points_mm.size() != views[v].image_points_px.size())
      return Fail(CalibrationStatus::kInvalidInput,
                  "view '" + views[v].name + "': needs at least 4 corners");
    // Each view's start: posed through the initial port by the pose tools.
    const PoseEstimate e = EstimatePose(start, views[v].object_points_mm,
                                        views[v].image_points_px, pose_options);
    if (!e.ok())
      return Fail(
          CalibrationStatus::kNoStartPose,
          "view '" + views[v].name + "': no start pose through the port: " + e.message);
    const Eigen::Vector3d aa = AngleAxisFromRotation(e.best().cam_from_station.rotation);
    for (int i = 0; i < 3; ++i) {
      poses[v][i] = aa[i];
      poses[v][3 + i] = e.best().cam_from_station.translation[i];
    }
  }
  std::array<double, N> port = model.values;
  std::array<bool, N> held{};
  for (int k : model.held) held[k] = true;
  ceres::Problem problem;
  int residuals = 0;
  for (std::size_t v = 0; v < views.size(); ++v)
    for (std::size_t i = 0; i < views[v].object_points_mm.size(); ++i) {
      problem.AddResidualBlock(
          new PortCornerCost<N>(&in_air, &model, &held, views[v].object_points_mm[i],
                                views[v].image_points_px[i]),
          huber_px > 0.0 ? new ceres::HuberLoss(huber_px) : nullptr, port.data(),
          poses[v].data());
      residuals += 2;
    }
  bool prior = false;
  Eigen::Matrix<double, N, N> A = Eigen::Matrix<double, N, N>::Zero();
  for (int k = 0; k < N; ++k)
    if (model.prior_sigma[k] > 0.0) {
      A(k, k) = model.prior_scale_px / model.prior_sigma[k];
      prior = true;
    }
  if (prior) {
    const Eigen::Matrix<double, N, 1> b =
        Eigen::Map<const Eigen::Matrix<double, N, 1>>(model.values.data());
    problem.AddResidualBlock(new ceres::NormalPrior(ceres::Matrix(A), ceres::Vector(b)),
                             nullptr, port.data());
  }
  const int num_held = static_cast<int>(model.held.size());
  if (num_held == N)
    problem.SetParameterBlockConstant(port.data());
  else if (num_held > 0)
    problem.SetManifold(port.data(), new ceres::SubsetManifold(N, model.held));
  // Keep the solver inside the physical range (Validate's).
  for (int k = 0; k < N; ++k) {
    problem.SetParameterLowerBound(port.data(), k, model.bounds[k].first);
    problem.SetParameterUpperBound(port.data(), k, model.bounds[k].second);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.max_num_iterations = max_iterations;
  ApplyTolerances(kRefractiveTolerances, &so);
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  RefractiveResult r;
  r.iterations = static_cast<int>(summary.iterations.size());
  r.termination =
      TerminationFromCeres(summary.termination_type, summary.IsSolutionUsable());
  r.termination_message = summary.message;
  if (!summary.IsSolutionUsable())
    return Fail(CalibrationStatus::kSolverFailed, "Ceres: " + summary.message);
  r.camera = in_air;
  model.apply(model, port.data(), &r.camera);
  if (!r.camera.Validate(&why))
    return Fail(CalibrationStatus::kSolverFailed,
                "port estimate left the physical range: " + why);
  double total_sq = 0.0;
  int total = 0;
  for (std::size_t v = 0; v < views.size(); ++v) {
    Rigid3d pose;
    pose.rotation =
        RotationFromAngleAxis(Eigen::Vector3d(poses[v][0], poses[v][1], poses[v][2]));
    pose.translation = Eigen::Vector3d(poses[v][3], poses[v][4], poses[v][5]);
    r.cam_from_target.push_back(pose);
    double sq = 0.0;
    for (std::size_t i = 0; i < views[v].object_points_mm.size(); ++i) {
      const auto px = Project(r.camera, pose * views[v].object_points_mm[i]);
      if (!px)
        return Fail(CalibrationStatus::kSolverFailed,
                    "view '" + views[v].name + "': a corner is not in the water");
      sq += (*px - views[v].image_points_px[i]).squaredNorm();
    }
    r.per_view_rms_px.push_back(std::sqrt(sq / views[v].object_points_mm.size()));
    total_sq += sq;
    total += static_cast<int>(views[v].object_points_mm.size());
  }
  r.rms_px = std::sqrt(total_sq / total);
  r.parameter_names.assign(model.names.begin(), model.names.end());
  const int free_params = N - num_held + 6 * static_cast<int>(views.size());
  if (num_held == N)
    r.parameter_sigma.assign(N, 0.0);  // all held: no uncertainty of their own
  if (num_held < N && residuals > free_params) {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;
    ceres::Covariance covariance(co);
    const std::vector<std::pair<const double*, const double*>> block = {
        {port.data(), port.data()}};
    if (covariance.Compute(block, &problem)) {
      double c[N * N];
      covariance.GetCovarianceBlock(port.data(), port.data(), c);
      const double s2 = total_sq / (residuals - free_params);
      for (int i = 0; i < N; ++i)
        r.parameter_sigma.push_back(std::sqrt(std::max(0.0, c[(N + 1) * i] * s2)));
    }
  }
  r.status = CalibrationStatus::kOk;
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

bool DomeRefractiveOptions::Validate(std::string* error) const {
  std::string why;
  if (!initial_dome.Validate(&why)) {
  } else if (max_iterations < 1) {
    why = "max_iterations: must be at least 1";
  } else if (!(huber_px >= 0.0) || !std::isfinite(huber_px)) {
    why = "huber_px: must be >= 0";
  } else if (!(radius_tolerance_mm >= 0.0) || !std::isfinite(radius_tolerance_mm)) {
    why = "radius_tolerance_mm: must be >= 0";
  } else if (radius_tolerance_mm >= 0.5 * initial_dome.ThicknessMm()) {
    why = "radius_tolerance_mm: must be below half the shell's thickness (" +
          std::to_string(0.5 * initial_dome.ThicknessMm()) +
          " mm), so the radii cannot cross";
  }
  if (!why.empty() && error) *error = why;
  return why.empty();
}

RefractiveResult CalibrateFlatPort(const CameraModel& in_air,
                                   const std::vector<CalibrationView>& views,
                                   const RefractiveOptions& options) {
  std::string why;
  if (!options.Validate(&why)) return Fail(CalibrationStatus::kInvalidOptions, why);
  PortParameters<4> m;
  const FlatPort& p = options.initial_port;
  m.values = {p.distance_mm, p.tilt_x_deg, p.tilt_y_deg, p.water_index};
  m.names = {"distance_mm", "tilt_x_deg", "tilt_y_deg", "water_index"};
  m.bounds = {{{1e-3, 1e5}, {-59.0, 59.0}, {-59.0, 59.0}, {1.29, 1.40}}};
  if (!options.estimate_distance) m.held.push_back(0);
  if (!options.estimate_tilt) {
    m.held.push_back(1);
    m.held.push_back(2);
  }
  if (!options.estimate_water_index) m.held.push_back(3);
  m.apply = ApplyFlat;
  m.flat_base = p;
  return SolvePort(in_air, views, m, options.huber_px, options.max_iterations);
}

RefractiveResult CalibrateDomePort(const CameraModel& in_air,
                                   const std::vector<CalibrationView>& views,
                                   const DomeRefractiveOptions& options) {
  std::string why;
  if (!options.Validate(&why)) return Fail(CalibrationStatus::kInvalidOptions, why);
  PortParameters<6> m;
  const DomePort& d = options.initial_dome;
  m.values = {d.camera_offset_mm.x(), d.camera_offset_mm.y(), d.camera_offset_mm.z(),
              d.inner_radius_mm,      d.outer_radius_mm,      d.water_index};
  m.names = {"offset_x_mm",     "offset_y_mm",     "offset_z_mm",
             "inner_radius_mm", "outer_radius_mm", "water_index"};
  // The offset stays inside the dome by Validate's one rule (|offset| below
  // 0.9 of the inner radius), which bounds per axis cannot say: the box is
  // the start's magnitudes widened by one margin until its corner meets that
  // sphere, so every start Validate takes is inside it and no point of it
  // leaves the rule. The radii are not bounded by the tolerance but drawn to
  // the description by a prior of that 1-sigma: the radii and the offset
  // nearly trade for one another (a larger dome with a larger offset bends
  // rays alike), and hard bounds left the trust region crawling along them;
  // these bounds only keep the shell whole.
  const double tol = options.radius_tolerance_mm;
  const double reach = std::max(std::min(3.0 * tol, 0.49 * d.ThicknessMm()), 1e-9);
  if (options.radius_tolerance_mm > 0.0 &&
      !(3.0 * options.radius_tolerance_mm < 0.5 * d.inner_radius_mm))
    return Fail(CalibrationStatus::kInvalidOptions,
                "radius_tolerance_mm: must be below a sixth of the inner radius");
  // With the radii free the inner radius may shrink by `reach`.
  const double sphere = 0.9 * (d.inner_radius_mm - (tol > 0.0 ? reach : 0.0));
  const Eigen::Vector3d start = d.camera_offset_mm.cwiseAbs();
  if (!(start.norm() < sphere))
    return Fail(CalibrationStatus::kInvalidOptions,
                "camera_offset_mm: with the radii free (radius_tolerance_mm) the offset "
                "must stay below 0.9 of the smallest inner radius the fit may reach (" +
                    std::to_string(sphere / 0.9) + " mm)");
  const double s1 = start.sum(), s2 = start.squaredNorm();
  const double margin = (-s1 + std::sqrt(s1 * s1 - 3.0 * (s2 - sphere * sphere))) / 3.0;
  const Eigen::Vector3d box = start.array() + margin;
  m.bounds = {{{-box.x(), box.x()},
               {-box.y(), box.y()},
               {-box.z(), box.z()},
               {d.inner_radius_mm - reach, d.inner_radius_mm + reach},
               {d.outer_radius_mm - reach, d.outer_radius_mm + reach},
               {1.29, 1.40}}};
  if (!options.estimate_offset)
    for (int k : {0, 1, 2}) m.held.push_back(k);
  if (!(options.radius_tolerance_mm > 0.0)) {
    m.held.push_back(3);
    m.held.push_back(4);
  }
  if (!options.estimate_water_index) m.held.push_back(5);
  m.apply = ApplyDome;
  m.dome_base = d;
  if (!(tol > 0.0))
    return SolvePort(in_air, views, m, options.huber_px, options.max_iterations);
  // Radii free: the offset from the radii held first, and that solve's
  // corner RMS weighs the prior (a radius one tolerance off costs what a
  // corner one RMS off does).
  PortParameters<6> held = m;
  held.held.push_back(3);
  held.held.push_back(4);
  std::sort(held.held.begin(), held.held.end());
  const RefractiveResult first =
      SolvePort(in_air, views, held, options.huber_px, options.max_iterations);
  if (!first.ok()) return first;
  const Eigen::Vector3d& o = first.camera.dome_port->camera_offset_mm;
  m.values[0] = o.x();
  m.values[1] = o.y();
  m.values[2] = o.z();
  m.prior_sigma[3] = m.prior_sigma[4] = tol;
  m.prior_scale_px = std::max(first.rms_px, 1e-3);
  return SolvePort(in_air, views, m, options.huber_px, options.max_iterations);
}

namespace {

template <typename Calibrate, typename Options>
CrossValidation CrossValidatePort(const CameraModel& in_air,
                                  const std::vector<CalibrationView>& views,
                                  const Options& options, int folds,
                                  Calibrate calibrate) {
  return internal::CrossValidateViews(
      views, folds, [&](const std::vector<CalibrationView>& train) {
        const RefractiveResult r = calibrate(in_air, train, options);
        internal::FoldFit fit{r.ok(), r.message, r.camera, r.rms_px, 0};
        for (const auto& v : train)
          fit.points += static_cast<long>(v.object_points_mm.size());
        return fit;
      });
}

}  // namespace

CrossValidation CrossValidateFlatPort(const CameraModel& in_air,
                                      const std::vector<CalibrationView>& views,
                                      const RefractiveOptions& options, int folds) {
  return CrossValidatePort(in_air, views, options, folds, CalibrateFlatPort);
}

CrossValidation CrossValidateDomePort(const CameraModel& in_air,
                                      const std::vector<CalibrationView>& views,
                                      const DomeRefractiveOptions& options, int folds) {
  return CrossValidatePort(in_air, views, options, folds, CalibrateDomePort);
}

}  // namespace dockbench::calib

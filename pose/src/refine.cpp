#include "dockbench/pose/refine.h"

#include <ceres/ceres.h>
#include <ceres/jet.h>
// TinySolver leaves its cost unset when the function fails, which ours never
// does; gcc (12, -O3) warns about it inside the header once inlined.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <ceres/tiny_solver.h>
#pragma GCC diagnostic pop

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "dockbench/pose/ceres_termination.h"
#include "dockbench/pose/projection_jacobian.h"
#include "dockbench/pose/solver_tolerances.h"
#include "residuals.h"

namespace dockbench {
namespace {

using internal::AttitudePriorResidual;
using internal::PointResidual;

struct Problem {
  std::vector<PointResidual> points;
  std::optional<AttitudePriorResidual> prior;
};

Problem MakeProblem(const CameraModel& camera, const std::vector<Eigen::Vector3d>& P,
                    const std::vector<Eigen::Vector2d>& pixels, const Rigid3d& start,
                    const RefineOptions& options, double scale_mm,
                    const std::vector<double>& weights) {
  Problem problem;
  problem.points.reserve(P.size());
  for (std::size_t i = 0; i < P.size(); ++i)
    problem.points.push_back({&camera, start.rotation * P[i], pixels[i], scale_mm,
                              weights.empty() ? 1.0 : weights[i]});
  if (options.attitude_prior)
    problem.prior = internal::MakeAttitudePrior(start.rotation, options);
  return problem;
}

// All residuals stacked for ceres::TinySolver, with their Jacobian by the
// chain rule instead of autodiff in all six parameters: the rotation
// increment's derivative once per evaluation, each camera-frame point linear
// in it and in the translation, and the projection's derivative in the
// point's three coordinates (projection_jacobian.h). Autodiff of the whole
// residual carried six derivatives through every operation of the projection
// and distortion, where most of the hypothesis screening's time went
// (docs/benchmarks.md).
struct StackedResiduals {
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = 6 };
  const Problem* problem;

  int NumResiduals() const {
    return 2 * static_cast<int>(problem->points.size()) + (problem->prior ? 2 : 0);
  }

  bool operator()(const double* params, double* residuals, double* jacobian) const {
    if (!jacobian) {
      double Rd[9];
      ceres::AngleAxisToRotationMatrix(params, ceres::RowMajorAdapter3x3(Rd));
      int k = 0;
      for (const auto& p : problem->points) {
        p.WithRotation(Rd, params, residuals + k);
        k += 2;
      }
      if (problem->prior) (*problem->prior)(params, residuals + k);
      return true;
    }
    using Jet3 = ceres::Jet<double, 3>;
    const Jet3 delta[3] = {Jet3(params[0], 0), Jet3(params[1], 1), Jet3(params[2], 2)};
    Jet3 Rd[9];
    ceres::AngleAxisToRotationMatrix(delta, ceres::RowMajorAdapter3x3(Rd));
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 6>> J(jacobian, NumResiduals(), 6);
    int k = 0;
    for (const auto& p : problem->points) {
      Eigen::Vector3d x;  // the camera-frame point
      Eigen::Matrix<double, 3, 6> d_x;
      d_x.rightCols<3>() = p.translation_scale_mm * Eigen::Matrix3d::Identity();
      for (int r = 0; r < 3; ++r) {
        const Jet3 row = Rd[3 * r] * p.rotated_point.x() +
                         Rd[3 * r + 1] * p.rotated_point.y() +
                         Rd[3 * r + 2] * p.rotated_point.z();
        x[r] = row.a + params[3 + r] * p.translation_scale_mm;
        d_x.block<1, 3>(r, 0) = row.v.transpose();
      }
      Eigen::Vector2d pixel;
      Eigen::Matrix<double, 2, 3> d_pixel;
      if (ProjectWithJacobian(*p.camera, x, &pixel, &d_pixel)) {
        residuals[k] = (pixel.x() - p.observed_px.x()) * p.weight;
        residuals[k + 1] = (pixel.y() - p.observed_px.y()) * p.weight;
        J.middleRows<2>(k) = p.weight * (d_pixel * d_x);
      } else {
        residuals[k] = residuals[k + 1] = PointResidual::kBehindCameraResidualPx;
        J.middleRows<2>(k).setZero();
      }
      k += 2;
    }
    if (problem->prior) {
      using Jet6 = ceres::Jet<double, 6>;
      Jet6 all[6], prior[2];
      for (int i = 0; i < 6; ++i) all[i] = Jet6(params[i], i);
      (*problem->prior)(all, prior);
      for (int i = 0; i < 2; ++i) {
        residuals[k + i] = prior[i].a;
        J.row(k + i) = prior[i].v.transpose();
      }
    }
    return true;
  }
};

Rigid3d Apply(const Rigid3d& start, const Eigen::Matrix<double, 6, 1>& x,
              double scale_mm) {
  Rigid3d out;
  out.rotation = NearestRotation(RotationFromAngleAxis(x.head<3>()) * start.rotation);
  out.translation = x.tail<3>() * scale_mm;
  return out;
}

double LossRho(RobustLoss loss, double scale, double s) {
  // rho(s) for a squared residual norm s, as ceres defines Huber and Cauchy.
  switch (loss) {
    case RobustLoss::kNone:
      return s;
    case RobustLoss::kHuber: {
      const double b = scale * scale;
      return s > b ? 2.0 * std::sqrt(b * s) - b : s;
    }
    case RobustLoss::kCauchy: {
      const double b = scale * scale;
      return b * std::log1p(s / b);
    }
  }
  return s;
}

}  // namespace

const char* RobustLossName(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::kNone:
      return "none";
    case RobustLoss::kHuber:
      return "huber";
    case RobustLoss::kCauchy:
      return "cauchy";
  }
  return "unknown";
}

std::optional<RobustLoss> ParseRobustLoss(const std::string& name) {
  if (name == "none") return RobustLoss::kNone;
  if (name == "huber") return RobustLoss::kHuber;
  if (name == "cauchy") return RobustLoss::kCauchy;
  return std::nullopt;
}

bool RefineOptions::Validate(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(loss_scale_px > 0.0) || !std::isfinite(loss_scale_px))
    return fail("loss_scale_px: must be positive and finite");
  if (max_iterations < 1) return fail("max_iterations: must be at least 1");
  if (max_passes < 1 || max_passes > 100) return fail("max_passes: must be in [1, 100]");
  if (!(screening_relative_cost >= 0.0 && screening_relative_cost < 1.0))
    return fail("screening_relative_cost: must be in [0, 1)");
  if (!(prior_pixel_sigma_px > 0.0) || !std::isfinite(prior_pixel_sigma_px))
    return fail("prior_pixel_sigma_px: must be positive and finite");
  if (attitude_prior) {
    const auto& a = *attitude_prior;
    if (!std::isfinite(a.pitch_deg) || !std::isfinite(a.roll_deg))
      return fail("attitude_prior: pitch and roll must be finite");
    if (!(a.sigma_deg > 0.0) || !std::isfinite(a.sigma_deg))
      return fail("attitude_prior.sigma_deg: must be positive and finite");
  }
  return true;
}

namespace {
bool WeightsUsable(const std::vector<double>& weights, std::size_t n) {
  if (weights.empty()) return true;
  if (weights.size() != n) return false;
  for (double w : weights)
    if (!(w > 0.0) || !std::isfinite(w)) return false;
  return true;
}
}  // namespace

RefineResult EvaluatePose(const CameraModel& camera,
                          const std::vector<Eigen::Vector3d>& P,
                          const std::vector<Eigen::Vector2d>& pixels, const Rigid3d& pose,
                          const RefineOptions& options,
                          const std::vector<double>& weights) {
  RefineResult r;
  r.cam_from_station = pose;
  r.usable = pose.AllFinite() && P.size() == pixels.size() && !P.empty() &&
             WeightsUsable(weights, P.size());
  double sum_sq = 0.0;
  r.cost = 0.0;
  r.residuals_px.reserve(P.size());  // a search evaluates thousands of poses
  for (std::size_t i = 0; i < P.size() && r.usable; ++i) {
    const auto pixel = Project(camera, pose * P[i]);
    if (!pixel) {
      r.usable = false;
      break;
    }
    const Eigen::Vector2d res = *pixel - pixels[i];
    r.residuals_px.push_back(res);
    sum_sq += res.squaredNorm();
    const double w = weights.empty() ? 1.0 : weights[i];
    r.cost +=
        0.5 * LossRho(options.loss, options.loss_scale_px, w * w * res.squaredNorm());
  }
  if (!r.usable) {
    r.residuals_px.clear();
    r.termination_message =
        WeightsUsable(weights, P.size())
            ? "pose puts a point behind the camera"
            : "weights: one positive, finite weight per point expected";
    return r;
  }
  r.rms_px = std::sqrt(sum_sq / static_cast<double>(P.size()));
  if (options.attitude_prior) {
    const double zero[6] = {0, 0, 0, 0, 0, 0};
    double res[2];
    internal::MakeAttitudePrior(pose.rotation, options)(zero, res);
    r.cost += 0.5 * (res[0] * res[0] + res[1] * res[1]);
  }
  r.usable = std::isfinite(r.cost);
  return r;
}

RefineResult RefinePose(const CameraModel& camera, const std::vector<Eigen::Vector3d>& P,
                        const std::vector<Eigen::Vector2d>& pixels,
                        const Rigid3d& initial, const RefineOptions& options,
                        const std::vector<double>& weights) {
  RefineResult failed;
  std::string why;
  if (!options.Validate(&why) || P.size() != pixels.size() || P.empty() ||
      !initial.AllFinite()) {
    failed.termination_message = why.empty() ? "invalid input" : why;
    return failed;
  }
  if (!WeightsUsable(weights, P.size())) {
    failed.termination_message =
        "weights: one positive, finite weight per point expected";
    return failed;
  }
  Rigid3d pose = initial;
  int iterations = 0;
  Termination termination = Termination::kNotRun;
  std::string message;
  // Re-centre the increment chart when a solve moved far, so delta stays
  // small; and go on while a pass ends at its iteration cap and still lowers
  // the cost, so that the cap does not decide the answer (a long flat valley
  // of the planar ambiguity at range needs more than one pass).
  double last_cost = std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < options.max_passes; ++pass) {
    const double scale_mm = std::max(pose.translation.norm(), 1e-9);
    const Problem problem =
        MakeProblem(camera, P, pixels, pose, options, scale_mm, weights);
    Eigen::Matrix<double, 6, 1> x;
    x << 0, 0, 0, pose.translation / scale_mm;
    if (options.loss == RobustLoss::kNone) {
      StackedResiduals stacked{&problem};
      // Cholesky without pivoting, cheaper than TinySolver's default LDLT: the
      // damped normal equations are positive definite, TinySolver adding
      // u * max(J'J_ii, 1e-6) > 0 to every diagonal entry.
      ceres::TinySolver<StackedResiduals, Eigen::LLT<Eigen::Matrix<double, 6, 6>>> solver;
      solver.options.max_num_iterations = options.max_iterations;
      ApplyTolerances(kPoseRefineTinySolverTolerances, &solver.options);
      if (options.screening_relative_cost > 0.0) {
        // TinySolver's function tolerance is an absolute change of
        // ||f||^2: scale it by the pass's starting value.
        Eigen::VectorXd f0(stacked.NumResiduals());
        stacked(x.data(), f0.data(), nullptr);
        solver.options.function_tolerance =
            std::max(solver.options.function_tolerance,
                     options.screening_relative_cost * f0.squaredNorm());
      }
      const auto& summary = solver.Solve(stacked, &x);
      iterations += summary.iterations;
      termination = Termination::kConverged;
      switch (summary.status) {
        case decltype(solver)::GRADIENT_TOO_SMALL:
          message = "converged: gradient tolerance";
          break;
        case decltype(solver)::RELATIVE_STEP_SIZE_TOO_SMALL:
          message = "converged: parameter tolerance";
          break;
        case decltype(solver)::COST_TOO_SMALL:
          message = "converged: cost below threshold";
          break;
        case decltype(solver)::COST_CHANGE_TOO_SMALL:
          message = "converged: function tolerance";
          break;
        default:
          termination = Termination::kIterationLimit;
          message = "no convergence: maximum iterations";
      }
    } else {
      ceres::Problem::Options problem_options;
      problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
      problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
      ceres::Problem cp(problem_options);
      for (const auto& p : problem.points) {
        ceres::LossFunction* loss = options.loss == RobustLoss::kHuber
                                        ? static_cast<ceres::LossFunction*>(
                                              new ceres::HuberLoss(options.loss_scale_px))
                                        : new ceres::CauchyLoss(options.loss_scale_px);
        cp.AddResidualBlock(
            new ceres::AutoDiffCostFunction<PointResidual, 2, 6>(new PointResidual(p)),
            loss, x.data());
      }
      if (problem.prior)
        cp.AddResidualBlock(new ceres::AutoDiffCostFunction<AttitudePriorResidual, 2, 6>(
                                new AttitudePriorResidual(*problem.prior)),
                            nullptr, x.data());
      ceres::Solver::Options so;
      so.linear_solver_type = ceres::DENSE_QR;
      so.max_num_iterations = options.max_iterations;
      ApplyTolerances(kPoseRefineTolerances, &so);
      so.function_tolerance = std::max(so.function_tolerance,
                                       options.screening_relative_cost);  // relative here
      so.logging_type = ceres::SILENT;
      ceres::Solver::Summary summary;
      ceres::Solve(so, &cp, &summary);
      iterations += static_cast<int>(summary.iterations.size());
      // A solve stopped at its cap goes on to another pass, as TinySolver's
      // does (it used to count as converged and stop there).
      termination =
          TerminationFromCeres(summary.termination_type, summary.IsSolutionUsable());
      const char* prefix = termination == Termination::kConverged ? "converged: "
                           : termination == Termination::kIterationLimit
                               ? "no convergence: "
                               : "failed: ";
      message = prefix + summary.message;
    }
    const Rigid3d next = Apply(pose, x, scale_mm);
    const double moved = x.head<3>().norm();
    pose = next;
    if (!pose.AllFinite()) break;
    const bool at_cap = termination == Termination::kIterationLimit;
    const double cost =
        at_cap ? EvaluatePose(camera, P, pixels, pose, options, weights).cost : 0.0;
    if (at_cap && cost < last_cost * (1.0 - 1e-9)) {
      last_cost = cost;
      continue;
    }
    if (moved < 0.3) break;
  }
  RefineResult r = EvaluatePose(camera, P, pixels, pose, options, weights);
  r.iterations = iterations;
  if (r.usable) {
    r.termination = termination;
    r.termination_message = message;
  } else {
    r.termination = Termination::kFailed;  // the message says why
  }
  return r;
}

}  // namespace dockbench

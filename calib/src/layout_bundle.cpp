#include "dockbench/calib/layout_bundle.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>

#include "dockbench/io/layout_io.h"
#include "dockbench/io/report_format.h"
#include "dockbench/pose/solver_tolerances.h"

namespace dockbench::calib {
namespace {

// Weight of the gauge conditions (residuals in mm). The reprojection cost is
// invariant along the gauge, so any weight holds the conditions exactly at
// the minimum; the weight sets only how stiff the problem is (1e3 made the
// pool footage's solve crawl for hundreds of iterations) and how much of a
// sigma the gauge directions add to the lights' (1/weight mm: 0.1 mm here).
constexpr double kGaugeWeightPerMm = 10.0;
// Frames dropped as unexplained, then re-solved, at most this many times.
constexpr int kMaxRejectionRounds = 5;

struct ReprojectionCost {
  const CameraModel* camera;
  Eigen::Vector2d observed_px;
  double inv_sigma;

  template <typename T>
  bool operator()(const T* pose, const T* light, T* residual) const {
    T x[3];
    ceres::AngleAxisRotatePoint(pose, light, x);
    for (int i = 0; i < 3; ++i) x[i] += pose[3 + i];
    T pixel[2];
    if (!ProjectPoint(*camera, x, pixel)) {
      // Behind the camera: large and flat, so the trust region rejects the step.
      residual[0] = residual[1] = T(1e6);
      return true;
    }
    residual[0] = (pixel[0] - observed_px.x()) * inv_sigma;
    residual[1] = (pixel[1] - observed_px.y()) * inv_sigma;
    return true;
  }
};

// The same with the camera's intrinsics a parameter block too: fx, fy, cx,
// cy, then the 8 radial-tangential coefficients (pinhole, no port, no skew).
struct ReprojectionWithIntrinsicsCost {
  Eigen::Vector2d observed_px;
  double inv_sigma;

  template <typename T>
  bool operator()(const T* pose, const T* light, const T* intrinsics, T* residual) const {
    T x[3];
    ceres::AngleAxisRotatePoint(pose, light, x);
    for (int i = 0; i < 3; ++i) x[i] += pose[3 + i];
    if (!(x[2] > T(0))) {
      residual[0] = residual[1] = T(1e6);
      return true;
    }
    T xd, yd;
    DistortRadTan(intrinsics + 4, x[0] / x[2], x[1] / x[2], &xd, &yd);
    residual[0] = (intrinsics[0] * xd + intrinsics[2] - observed_px.x()) * inv_sigma;
    residual[1] = (intrinsics[1] * yd + intrinsics[3] - observed_px.y()) * inv_sigma;
    return true;
  }
};

// The gauge conditions of layout_fit.h over all lights (one parameter block each).
struct GaugeCost {
  std::vector<Eigen::Vector3d> start_mm;
  Eigen::Vector3d start_centroid_mm;
  double start_rms_radius_mm;
  int scale_a = -1, scale_b = -1;  // indices; -1: scale by RMS radius
  double scale_distance_mm = 0.0;

  template <typename T>
  bool operator()(T const* const* lights, T* residual) const {
    const int n = static_cast<int>(start_mm.size());
    T c[3] = {T(0), T(0), T(0)};
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) c[k] += lights[i][k] / T(n);
    for (int k = 0; k < 3; ++k)
      residual[k] = (c[k] - T(start_centroid_mm[k])) * T(kGaugeWeightPerMm);
    T cross[3] = {T(0), T(0), T(0)};
    T radius2(0);
    for (int i = 0; i < n; ++i) {
      const T p[3] = {lights[i][0] - c[0], lights[i][1] - c[1], lights[i][2] - c[2]};
      const Eigen::Vector3d q = start_mm[i] - start_centroid_mm;
      cross[0] += p[1] * q.z() - p[2] * q.y();
      cross[1] += p[2] * q.x() - p[0] * q.z();
      cross[2] += p[0] * q.y() - p[1] * q.x();
      radius2 += p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
    }
    // Divided by n * radius: a rotation of the fitted layout by a small angle
    // a gives a residual of about a * radius, i.e. millimetres at the rim.
    const T norm(n * start_rms_radius_mm);
    for (int k = 0; k < 3; ++k) residual[3 + k] = cross[k] / norm * T(kGaugeWeightPerMm);
    if (scale_a >= 0) {
      T d2(0);
      for (int k = 0; k < 3; ++k)
        d2 += (lights[scale_a][k] - lights[scale_b][k]) *
              (lights[scale_a][k] - lights[scale_b][k]);
      residual[6] = (sqrt(d2) - T(scale_distance_mm)) * T(kGaugeWeightPerMm);
    } else {
      residual[6] =
          (sqrt(radius2 / T(n)) - T(start_rms_radius_mm)) * T(kGaugeWeightPerMm);
    }
    return true;
  }
};

// The reports' number format, with -0 written as 0.
std::string Fixed(double v, int digits) {
  return io::report_format::Fixed(v == 0.0 ? 0.0 : v, digits);
}

struct Observation {
  int frame, light;
  Eigen::Vector2d pixel;
  double sigma;
};

}  // namespace

const char* LayoutFitStatusName(LayoutFitStatus s) {
  switch (s) {
    case LayoutFitStatus::kOk:
      return "ok";
    case LayoutFitStatus::kInvalidInput:
      return "invalid_input";
    case LayoutFitStatus::kTooFewFrames:
      return "too_few_frames";
    case LayoutFitStatus::kNoConvergence:
      return "no_convergence";
    case LayoutFitStatus::kSingular:
      return "singular";
  }
  return "unknown";
}

bool LayoutFitOptions::Validate(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(huber_sigmas > 0.0 && huber_sigmas < 1e6))
    return fail("huber_sigmas: must be in (0, 1e6)");
  if (!(sigma_floor_px >= 0.0 && sigma_floor_px < 1e3))
    return fail("sigma_floor_px: must be in [0, 1000)");
  if (!(scale_distance_mm == 0.0 || (scale_distance_mm >= kMinScaleDistanceMm &&
                                     scale_distance_mm <= kMaxScaleDistanceMm)))
    return fail(
        "scale_distance_mm: the distance between two lights must be in [1, 100000] mm "
        "(0: no scale)");
  if (scale_distance_mm > 0.0 && scale_ids[0] == scale_ids[1])
    return fail("scale distance: the two light ids must differ");
  if (min_lights_per_frame < 3 || min_lights_per_frame > 1000)
    return fail("min_lights_per_frame: must be in [3, 1000]");
  if (max_iterations < 1 || max_iterations > 100000)
    return fail("max_iterations: must be in [1, 100000]");
  if (!(max_frame_rms_factor >= 0.0 && max_frame_rms_factor < 1e6) ||
      !(min_frame_rms_limit_px >= 0.0 && min_frame_rms_limit_px < 1e6))
    return fail(
        "frame rejection: max_frame_rms_factor and min_frame_rms_limit_px must be >= 0");
  return true;
}

namespace {

// The bundle adjustment of FitLayout: the observations of the usable frames,
// the parameters (a pose per frame, a position per light, the intrinsics),
// the Ceres problem, and the steps in the order they run. A step that fails
// sets the result's status and message and returns false.
class LayoutBundle {
 public:
  LayoutBundle(const CameraModel& camera, const Layout& start, const LayoutFitOptions& o)
      : camera_(camera),
        start_(start),
        o_(o),
        n_(static_cast<int>(start.landmarks.size())) {}

  bool Gather(const std::vector<LayoutFitFrame>& frames, LayoutFitResult* r);
  void Build();
  bool PoseAlone(LayoutFitResult* r);
  void FreeLights(int scale_a, int scale_b);
  bool SolveDroppingFrames(LayoutFitResult* r);
  bool Collect(LayoutFitResult* r);

 private:
  static bool Fail(LayoutFitResult* r, LayoutFitStatus status, const std::string& why) {
    r->status = status;
    r->message = why;
    return false;
  }
  // Each observation's squared reprojection error (px^2) at the current
  // parameters; the RMS over those of the kept frames that `take` selects.
  std::vector<double> SquaredResiduals() const;
  double RmsOver(const std::vector<double>& squared,
                 const std::function<bool(const Observation&)>& take) const;

  const CameraModel& camera_;
  const Layout& start_;
  const LayoutFitOptions& o_;
  const int n_;
  std::vector<Observation> obs_;
  std::vector<std::array<double, 6>> poses_;
  std::vector<Eigen::Vector3d> start_mm_;
  std::vector<std::array<double, 3>> lights_;
  std::array<double, 12> intrinsics_{};
  ceres::Problem problem_;
  std::vector<ceres::ResidualBlockId> block_of_;
  std::vector<bool> frame_active_;
  ceres::Solver::Options solver_;
  ceres::Solver::Summary summary_;
  std::vector<double> start_squared_;
};

bool LayoutBundle::Gather(const std::vector<LayoutFitFrame>& frames, LayoutFitResult* r) {
  for (const auto& f : frames) {
    if (f.landmark_ids.size() != f.pixels_px.size() ||
        (!f.sigmas_px.empty() && f.sigmas_px.size() != f.pixels_px.size()))
      return Fail(r, LayoutFitStatus::kInvalidInput,
                  "frame " + f.name + ": ids, pixels and sigmas differ in number");
    if (!f.cam_from_station.AllFinite())
      return Fail(r, LayoutFitStatus::kInvalidInput,
                  "frame " + f.name + ": the starting pose is not finite");
    if (static_cast<int>(f.landmark_ids.size()) < o_.min_lights_per_frame) continue;
    const int frame = static_cast<int>(poses_.size());
    std::map<int, int> seen;
    for (std::size_t k = 0; k < f.landmark_ids.size(); ++k) {
      const int light = start_.IndexOf(f.landmark_ids[k]);
      if (light < 0)
        return Fail(r, LayoutFitStatus::kInvalidInput,
                    "frame " + f.name + ": light id " +
                        std::to_string(f.landmark_ids[k]) + " is not in the layout");
      if (seen[light]++)
        return Fail(r, LayoutFitStatus::kInvalidInput,
                    "frame " + f.name + ": light id " +
                        std::to_string(f.landmark_ids[k]) + " given twice");
      const double sigma =
          std::max(o_.sigma_floor_px,
                   f.sigmas_px.empty() || !(f.sigmas_px[k] > 0.0) ? 1.0 : f.sigmas_px[k]);
      if (!f.pixels_px[k].allFinite() || !std::isfinite(sigma))
        return Fail(r, LayoutFitStatus::kInvalidInput,
                    "frame " + f.name + ": a pixel or sigma is not finite");
      obs_.push_back({frame, light, f.pixels_px[k], sigma});
    }
    std::array<double, 6> p;
    const Eigen::Vector3d aa = AngleAxisFromRotation(f.cam_from_station.rotation);
    for (int k = 0; k < 3; ++k) {
      p[k] = aa[k];
      p[3 + k] = f.cam_from_station.translation[k];
    }
    poses_.push_back(p);
    r->frames_used.push_back(f.name);
  }
  if (poses_.size() < 2)
    return Fail(r, LayoutFitStatus::kTooFewFrames,
                "fewer than 2 frames with at least " +
                    std::to_string(o_.min_lights_per_frame) + " identified lights");
  return true;
}

void LayoutBundle::Build() {
  start_mm_ = start_.Positions();
  lights_.resize(n_);
  for (int i = 0; i < n_; ++i)
    for (int k = 0; k < 3; ++k) lights_[i][k] = start_mm_[i][k];
  intrinsics_ = {camera_.fx_px, camera_.fy_px, camera_.cx_px, camera_.cy_px};
  for (int k = 0; k < 8; ++k) intrinsics_[4 + k] = camera_.distortion[k];
  block_of_.resize(obs_.size());
  for (std::size_t k = 0; k < obs_.size(); ++k) {
    const Observation& ob = obs_[k];
    if (o_.free_intrinsics) {
      auto* cost =
          new ceres::AutoDiffCostFunction<ReprojectionWithIntrinsicsCost, 2, 6, 3, 12>(
              new ReprojectionWithIntrinsicsCost{ob.pixel, 1.0 / ob.sigma});
      block_of_[k] = problem_.AddResidualBlock(
          cost, new ceres::HuberLoss(o_.huber_sigmas), poses_[ob.frame].data(),
          lights_[ob.light].data(), intrinsics_.data());
    } else {
      auto* cost = new ceres::AutoDiffCostFunction<ReprojectionCost, 2, 6, 3>(
          new ReprojectionCost{&camera_, ob.pixel, 1.0 / ob.sigma});
      block_of_[k] =
          problem_.AddResidualBlock(cost, new ceres::HuberLoss(o_.huber_sigmas),
                                    poses_[ob.frame].data(), lights_[ob.light].data());
    }
  }
  frame_active_.assign(poses_.size(), true);
  // Held through the first solve; then fx, fy, cx, cy, k1, k2 free.
  if (o_.free_intrinsics) problem_.SetParameterBlockConstant(intrinsics_.data());
  for (int i = 0; i < n_; ++i)
    if (!problem_.HasParameterBlock(lights_[i].data()))
      problem_.AddParameterBlock(lights_[i].data(), 3);
  solver_.linear_solver_type = ceres::SPARSE_SCHUR;
  solver_.max_num_iterations = o_.max_iterations;
  ApplyTolerances(kLayoutFitTolerances, &solver_);
  solver_.num_threads = 1;
}

std::vector<double> LayoutBundle::SquaredResiduals() const {
  std::vector<double> squared(obs_.size());
  for (std::size_t k = 0; k < obs_.size(); ++k) {
    const Observation& ob = obs_[k];
    double residual[2];
    if (o_.free_intrinsics)
      ReprojectionWithIntrinsicsCost{ob.pixel, 1.0}(poses_[ob.frame].data(),
                                                    lights_[ob.light].data(),
                                                    intrinsics_.data(), residual);
    else
      ReprojectionCost{&camera_, ob.pixel, 1.0}(poses_[ob.frame].data(),
                                                lights_[ob.light].data(), residual);
    squared[k] = residual[0] * residual[0] + residual[1] * residual[1];
  }
  return squared;
}

double LayoutBundle::RmsOver(const std::vector<double>& squared,
                             const std::function<bool(const Observation&)>& take) const {
  double sum = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < obs_.size(); ++k)
    if (frame_active_[obs_[k].frame] && take(obs_[k])) sum += squared[k], ++count;
  return std::sqrt(sum / std::max(1, count));
}

// First the poses alone on the starting layout: the honest "before".
bool LayoutBundle::PoseAlone(LayoutFitResult* r) {
  for (int i = 0; i < n_; ++i) problem_.SetParameterBlockConstant(lights_[i].data());
  ceres::Solve(solver_, &problem_, &summary_);
  if (!summary_.IsSolutionUsable())
    return Fail(r, LayoutFitStatus::kNoConvergence,
                "posing the frames on the starting layout: " + summary_.message);
  // Kept per observation: the "before" is reported over the frames the fit keeps.
  start_squared_ = SquaredResiduals();
  return true;
}

// Then the lights free: those seen in at least two frames, under the gauge
// conditions of layout_fit.h.
void LayoutBundle::FreeLights(int scale_a, int scale_b) {
  std::vector<double*> light_blocks;
  for (int i = 0; i < n_; ++i) {
    light_blocks.push_back(lights_[i].data());
    std::map<int, int> frames_of;
    for (const auto& ob : obs_)
      if (ob.light == i) ++frames_of[ob.frame];
    if (frames_of.size() >= 2) {
      problem_.SetParameterBlockVariable(lights_[i].data());
      if (o_.planar)
        problem_.SetManifold(lights_[i].data(), new ceres::SubsetManifold(3, {2}));
    }
  }
  if (o_.free_intrinsics) {
    problem_.SetParameterBlockVariable(intrinsics_.data());
    problem_.SetManifold(intrinsics_.data(),
                         new ceres::SubsetManifold(12, {6, 7, 8, 9, 10, 11}));
  }
  auto* g = new GaugeCost{start_mm_, Eigen::Vector3d::Zero(), 0.0, scale_a,
                          scale_b,   o_.scale_distance_mm};
  for (const auto& q : start_mm_) g->start_centroid_mm += q / n_;
  double r2 = 0.0;
  for (const auto& q : start_mm_) r2 += (q - g->start_centroid_mm).squaredNorm();
  g->start_rms_radius_mm = std::sqrt(r2 / n_);
  auto* gauge = new ceres::DynamicAutoDiffCostFunction<GaugeCost, 4>(g);
  for (int i = 0; i < n_; ++i) gauge->AddParameterBlock(3);
  gauge->SetNumResiduals(7);
  problem_.AddResidualBlock(gauge, nullptr, light_blocks);
}

// Solve, then drop the frames the fit does not explain (a wrong identity
// that passed a widened gate, a combed frame) and solve again.
bool LayoutBundle::SolveDroppingFrames(LayoutFitResult* r) {
  for (int round = 0;; ++round) {
    ceres::Solve(solver_, &problem_, &summary_);
    r->iterations += static_cast<int>(summary_.iterations.size());
    if (!summary_.IsSolutionUsable() ||
        summary_.termination_type == ceres::NO_CONVERGENCE)
      return Fail(
          r, LayoutFitStatus::kNoConvergence,
          "the bundle adjustment: " + summary_.message +
              (o_.planar ? std::string()
                         : " (frames from nearly one viewpoint leave each light's "
                           "depth undetermined: "
                           "keep the lights in their plane, or add frames from "
                           "other viewpoints)"));
    if (round == kMaxRejectionRounds || !(o_.max_frame_rms_factor > 0.0)) return true;
    const std::vector<double> squared = SquaredResiduals();
    std::vector<double> sum(poses_.size(), 0.0);
    std::vector<int> count(poses_.size(), 0);
    for (std::size_t k = 0; k < obs_.size(); ++k) {
      if (!frame_active_[obs_[k].frame]) continue;
      sum[obs_[k].frame] += squared[k];
      ++count[obs_[k].frame];
    }
    std::vector<double> rms;
    for (std::size_t f = 0; f < poses_.size(); ++f)
      if (frame_active_[f]) rms.push_back(std::sqrt(sum[f] / count[f]));
    std::nth_element(rms.begin(), rms.begin() + rms.size() / 2, rms.end());
    const double limit = std::max(o_.max_frame_rms_factor * rms[rms.size() / 2],
                                  o_.min_frame_rms_limit_px);
    bool dropped = false;
    for (std::size_t f = 0; f < poses_.size(); ++f) {
      if (!frame_active_[f] || std::sqrt(sum[f] / count[f]) <= limit) continue;
      frame_active_[f] = false;
      dropped = true;
      r->frames_rejected.push_back({r->frames_used[f], std::sqrt(sum[f] / count[f])});
      for (std::size_t k = 0; k < obs_.size(); ++k)
        if (obs_[k].frame == static_cast<int>(f))
          problem_.RemoveResidualBlock(block_of_[k]);
      problem_.RemoveParameterBlock(poses_[f].data());
    }
    if (!dropped) return true;
    if (std::count(frame_active_.begin(), frame_active_.end(), true) < 2)
      return Fail(
          r, LayoutFitStatus::kTooFewFrames,
          "fewer than 2 frames left after dropping those the fit does not explain");
  }
}

// The residuals, the covariance of the lights (scaled by the fit's reduced
// chi-square: the centroid sigmas leave out what the real footage has,
// interlacing, halos on the rim, and the residuals say how much), the
// fitted layout and poses.
bool LayoutBundle::Collect(LayoutFitResult* r) {
  auto every = [](const Observation&) { return true; };
  const std::vector<double> fitted_squared = SquaredResiduals();
  r->rms_fitted_px = RmsOver(fitted_squared, every);
  r->rms_start_px = RmsOver(start_squared_, every);
  r->observations = 0;
  for (auto& l : r->lights) l.observations = 0;
  for (const auto& ob : obs_)
    if (frame_active_[ob.frame]) ++r->observations, ++r->lights[ob.light].observations;
  std::vector<std::pair<const double*, const double*>> blocks;
  for (int i = 0; i < n_; ++i)
    if (!problem_.IsParameterBlockConstant(lights_[i].data()))
      blocks.push_back({lights_[i].data(), lights_[i].data()});
  ceres::Covariance::Options cov_options;
  // The gauge residual makes the system full rank: a sparse QR suffices.
  cov_options.algorithm_type = ceres::SPARSE_QR;
  ceres::Covariance covariance(cov_options);
  if (o_.free_intrinsics) blocks.push_back({intrinsics_.data(), intrinsics_.data()});
  // Degrees of freedom over the frames kept: a dropped frame's pose is no
  // longer a parameter, nor are its observations data.
  const int kept_frames =
      static_cast<int>(std::count(frame_active_.begin(), frame_active_.end(), true));
  const int dof = 2 * r->observations - 6 * kept_frames -
                  (o_.planar ? 2 : 3) *
                      static_cast<int>(blocks.size() - (o_.free_intrinsics ? 1 : 0)) +
                  7 - (o_.free_intrinsics ? 6 : 0);
  const double variance = dof > 0 ? 2.0 * summary_.final_cost / dof : 1.0;
  if (!covariance.Compute(blocks, &problem_))
    return Fail(r, LayoutFitStatus::kSingular,
                "the lights' covariance is singular: frames too alike or too few");
  if (o_.free_intrinsics) {
    r->camera.fx_px = intrinsics_[0];
    r->camera.fy_px = intrinsics_[1];
    r->camera.cx_px = intrinsics_[2];
    r->camera.cy_px = intrinsics_[3];
    for (int k = 0; k < 8; ++k) r->camera.distortion[k] = intrinsics_[4 + k];
    if (r->camera.distortion_model == DistortionModel::kNone) {
      r->camera.distortion_model = DistortionModel::kRadTan;
      r->camera.num_distortion = 5;
    }
    r->camera.num_distortion = std::max(r->camera.num_distortion, 2);
    std::vector<double> c(144);
    covariance.GetCovarianceBlock(intrinsics_.data(), intrinsics_.data(), c.data());
    for (int k = 0; k < 6; ++k)
      r->intrinsic_sigmas[k] = std::sqrt(std::max(0.0, c[13 * k] * variance));
  }
  r->layout = start_;
  for (int i = 0; i < n_; ++i) {
    LightFit& l = r->lights[i];
    l.id = start_.landmarks[i].id;
    l.start_mm = start_mm_[i];
    l.fitted_mm = Eigen::Vector3d(lights_[i][0], lights_[i][1], lights_[i][2]);
    r->layout.landmarks[i].position_in_station_mm = l.fitted_mm;
    if (!problem_.IsParameterBlockConstant(lights_[i].data())) {
      double c[9];
      covariance.GetCovarianceBlock(lights_[i].data(), lights_[i].data(), c);
      for (int k = 0; k < 3; ++k)
        l.sigma_mm[k] = std::sqrt(std::max(0.0, c[4 * k] * variance));
    }
    l.rms_px =
        RmsOver(fitted_squared, [i](const Observation& ob) { return ob.light == i; });
  }
  std::vector<std::string> used;
  for (std::size_t f = 0; f < poses_.size(); ++f) {
    if (!frame_active_[f]) continue;
    used.push_back(r->frames_used[f]);
    const auto& p = poses_[f];
    Rigid3d t;
    t.rotation = RotationFromAngleAxis(Eigen::Vector3d(p[0], p[1], p[2]));
    t.translation = Eigen::Vector3d(p[3], p[4], p[5]);
    r->cam_from_station.push_back(t);
  }
  r->frames_used = used;
  return true;
}

}  // namespace

LayoutFitResult FitLayout(const CameraModel& camera, const Layout& start,
                          const std::vector<LayoutFitFrame>& frames,
                          const LayoutFitOptions& o) {
  LayoutFitResult r;
  auto fail = [&](LayoutFitStatus status, const std::string& why) {
    r.status = status;
    r.message = why;
    return r;
  };
  std::string why;
  if (!o.Validate(&why)) return fail(LayoutFitStatus::kInvalidInput, why);
  if (!start.Validate(&why))
    return fail(LayoutFitStatus::kInvalidInput, "layout: " + why);
  if (o.free_intrinsics && (camera.HasPort() || camera.skew_px != 0.0 ||
                            camera.distortion_model == DistortionModel::kFisheye))
    return fail(LayoutFitStatus::kInvalidInput,
                "free intrinsics: only a pinhole with radial-tangential (or no) "
                "distortion, no port and no skew");
  r.camera = camera;
  r.intrinsics_free = o.free_intrinsics;
  int scale_a = -1, scale_b = -1;
  if (o.scale_distance_mm > 0.0) {
    scale_a = start.IndexOf(o.scale_ids[0]);
    scale_b = start.IndexOf(o.scale_ids[1]);
    if (scale_a < 0 || scale_b < 0)
      return fail(LayoutFitStatus::kInvalidInput,
                  "scale distance: a light id is not in the layout");
  }
  LayoutBundle bundle(camera, start, o);
  if (!bundle.Gather(frames, &r)) return r;
  r.lights.resize(start.landmarks.size());
  bundle.Build();
  if (!bundle.PoseAlone(&r)) return r;
  bundle.FreeLights(scale_a, scale_b);
  if (!bundle.SolveDroppingFrames(&r) || !bundle.Collect(&r)) return r;
  if (!r.layout.Validate(&why))
    return fail(LayoutFitStatus::kSingular, "the fitted layout is degenerate: " + why);
  r.status = LayoutFitStatus::kOk;
  return r;
}

std::string FittedLayoutYaml(const LayoutFitResult& f, const std::string& layout_path) {
  std::ostringstream y;
  y << "# Fitted by `dockbench layout fit` from " << f.frames_used.size() << " frames ("
    << f.observations << " observations), starting from " << layout_path << ".\n";
  y << "# Reprojection RMS " << Fixed(f.rms_start_px, 3) << " px on the start, "
    << Fixed(f.rms_fitted_px, 3) << " px fitted. 1-sigma per light (mm):\n";
  for (const auto& l : f.lights)
    y << "#   " << l.id << ": " << Fixed(l.sigma_mm.x(), 1) << ", "
      << Fixed(l.sigma_mm.y(), 1) << ", " << Fixed(l.sigma_mm.z(), 1) << "\n";
  y << io::LayoutToYaml(f.layout);
  return y.str();
}

Outcome OutcomeOf(LayoutFitStatus status) {
  switch (status) {
    case LayoutFitStatus::kOk:
      return Outcome::kOk;
    case LayoutFitStatus::kInvalidInput:
      return Outcome::kInvalidInput;
    case LayoutFitStatus::kSingular:  // the frames do not determine every light
      return Outcome::kDegenerate;
    case LayoutFitStatus::kTooFewFrames:
    case LayoutFitStatus::kNoConvergence:
      return Outcome::kNoResult;
  }
  return Outcome::kNoResult;
}

}  // namespace dockbench::calib

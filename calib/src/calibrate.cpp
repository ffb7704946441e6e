#include "dockbench/calib/calibrate.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/calib3d.hpp>

#include "cross_validation.h"
#include "dockbench/pose/ceres_termination.h"
#include "dockbench/pose/estimate.h"
#include "dockbench/pose/solver_tolerances.h"
#include "intrinsics.h"

namespace dockbench::calib {
namespace {

using internal::NumDistortion;
using internal::ProjectNormalized;

// Pixel residual (projected - observed) of one corner. Blocks: intrinsics
// (fx, fy, cx, cy), distortion, the view's pose (angle-axis, t in mm).
struct CornerResidual {
  Eigen::Vector3d object;
  Eigen::Vector2d observed;
  DistortionModel model;
  bool same_focal;

  template <typename T>
  bool operator()(const T* intrinsics, const T* distortion, const T* pose,
                  T* residual) const {
    const T p[3] = {T(object.x()), T(object.y()), T(object.z())};
    T x[3];
    ceres::AngleAxisRotatePoint(pose, p, x);
    for (int i = 0; i < 3; ++i) x[i] += pose[3 + i];
    T u, v;
    ProjectNormalized(model, same_focal, intrinsics, distortion, x[0] / x[2], x[1] / x[2],
                      &u, &v);
    residual[0] = u - observed.x();
    residual[1] = v - observed.y();
    return true;
  }
};

// The unknowns, laid out as the residual reads them.
struct State {
  std::array<double, 4> intrinsics{};
  std::array<double, 5> distortion{};
  std::vector<std::array<double, 6>> poses;  // per input view
};

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Pixel -> normalized point of the model with zero distortion: the start
// for the per-view pose, before distortion is known.
cv::Point2d NormalizeUndistorted(DistortionModel model, const State& s,
                                 const Eigen::Vector2d& px) {
  double x = (px.x() - s.intrinsics[2]) / s.intrinsics[0];
  double y = (px.y() - s.intrinsics[3]) / s.intrinsics[1];
  if (model == DistortionModel::kFisheye) {
    // Equidistant with k = 0: the distorted radius is the angle.
    const double theta = std::min(std::hypot(x, y), 1.4);
    const double r = std::hypot(x, y);
    if (r > 1e-12) {
      x *= std::tan(theta) / r;
      y *= std::tan(theta) / r;
    }
  }
  return {x, y};
}

std::string Initialise(const std::vector<CalibrationView>& views, int width, int height,
                       const CalibrationOptions& options, State* s) {
  std::vector<std::vector<cv::Point3f>> object(views.size());
  std::vector<std::vector<cv::Point2f>> image(views.size());
  for (std::size_t v = 0; v < views.size(); ++v)
    for (std::size_t i = 0; i < views[v].object_points_mm.size(); ++i) {
      const auto& o = views[v].object_points_mm[i];
      const auto& p = views[v].image_points_px[i];
      object[v].emplace_back(static_cast<float>(o.x()), static_cast<float>(o.y()),
                             static_cast<float>(o.z()));
      image[v].emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
    }
  cv::Mat K;
  try {
    // Zhang's closed form from the views' homographies, as calibrateCamera starts.
    K = cv::initCameraMatrix2D(object, image, cv::Size(width, height),
                               options.fix_aspect_ratio ? 1.0 : 0.0);
  } catch (const cv::Exception& e) {
    return std::string("OpenCV initCameraMatrix2D: ") + e.what();
  }
  s->intrinsics = {K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 2),
                   K.at<double>(1, 2)};
  if (options.fix_principal_point) {
    s->intrinsics[2] = (width - 1) * 0.5;  // OpenCV's centre
    s->intrinsics[3] = (height - 1) * 0.5;
  }
  if (!(s->intrinsics[0] > 0.0) || !(s->intrinsics[1] > 0.0) ||
      !std::isfinite(s->intrinsics[0] + s->intrinsics[1]))
    return "the views do not determine a focal length (all targets parallel to the "
           "image?)";
  s->distortion.fill(0.0);
  s->poses.assign(views.size(), {});
  const cv::Mat identity = cv::Mat::eye(3, 3, CV_64F);
  for (std::size_t v = 0; v < views.size(); ++v) {
    std::vector<cv::Point2d> normalized;
    std::vector<cv::Point3d> points;
    for (std::size_t i = 0; i < views[v].object_points_mm.size(); ++i) {
      normalized.push_back(
          NormalizeUndistorted(options.model, *s, views[v].image_points_px[i]));
      const auto& o = views[v].object_points_mm[i];
      points.emplace_back(o.x(), o.y(), o.z());
    }
    cv::Mat rvec, tvec;
    bool ok = false;
    try {
      ok = cv::solvePnP(points, normalized, identity, cv::noArray(), rvec, tvec, false,
                        cv::SOLVEPNP_IPPE);
    } catch (const cv::Exception&) {
      ok = false;
    }
    if (!ok || tvec.at<double>(2) <= 0.0)
      return "view '" + views[v].name + "': no start pose (degenerate corners?)";
    for (int i = 0; i < 3; ++i) {
      s->poses[v][i] = rvec.at<double>(i);
      s->poses[v][3 + i] = tvec.at<double>(i);
    }
  }
  return "";
}

// Which corners and views take part.
struct Active {
  std::vector<char> view;
  std::vector<std::vector<char>> point;
};

std::vector<int> FixedDistortion(const CalibrationOptions& o) {
  std::vector<int> fixed;
  if (o.model != DistortionModel::kRadTan) return fixed;
  if (o.zero_tangent) {
    fixed.push_back(2);
    fixed.push_back(3);
  }
  if (o.fix_k3) fixed.push_back(4);
  return fixed;
}
std::vector<int> FixedIntrinsics(const CalibrationOptions& o) {
  std::vector<int> fixed;
  if (o.fix_aspect_ratio) fixed.push_back(1);
  if (o.fix_principal_point) {
    fixed.push_back(2);
    fixed.push_back(3);
  }
  return fixed;
}

void BuildProblem(const std::vector<CalibrationView>& views,
                  const CalibrationOptions& options, const Active& active, State* s,
                  ceres::Problem* problem, int* num_residuals) {
  *num_residuals = 0;
  const int nd = NumDistortion(options.model);
  for (std::size_t v = 0; v < views.size(); ++v) {
    if (!active.view[v]) continue;
    for (std::size_t i = 0; i < views[v].object_points_mm.size(); ++i) {
      if (!active.point[v][i]) continue;
      auto* functor =
          new CornerResidual{views[v].object_points_mm[i], views[v].image_points_px[i],
                             options.model, options.fix_aspect_ratio};
      ceres::CostFunction* cost =
          nd == 5
              ? static_cast<ceres::CostFunction*>(
                    new ceres::AutoDiffCostFunction<CornerResidual, 2, 4, 5, 6>(functor))
              : new ceres::AutoDiffCostFunction<CornerResidual, 2, 4, 4, 6>(functor);
      problem->AddResidualBlock(
          cost, options.huber_px > 0.0 ? new ceres::HuberLoss(options.huber_px) : nullptr,
          s->intrinsics.data(), s->distortion.data(), s->poses[v].data());
      *num_residuals += 2;
    }
  }
  const auto fi = FixedIntrinsics(options), fd = FixedDistortion(options);
  if (!fi.empty())
    problem->SetManifold(s->intrinsics.data(), new ceres::SubsetManifold(4, fi));
  if (!fd.empty())
    problem->SetManifold(s->distortion.data(), new ceres::SubsetManifold(nd, fd));
}

CameraModel ToCamera(const State& s, const CalibrationOptions& options, int width,
                     int height) {
  CameraModel c;
  c.name = "calibrated";
  c.width_px = width;
  c.height_px = height;
  c.fx_px = s.intrinsics[0];
  c.fy_px = options.fix_aspect_ratio ? s.intrinsics[0] : s.intrinsics[1];
  c.cx_px = s.intrinsics[2];
  c.cy_px = s.intrinsics[3];
  c.distortion_model = options.model;
  c.num_distortion = NumDistortion(options.model);
  for (int i = 0; i < c.num_distortion; ++i) c.distortion[i] = s.distortion[i];
  return c;
}

Rigid3d PoseOf(const std::array<double, 6>& p) {
  Rigid3d pose;
  pose.rotation = RotationFromAngleAxis(Eigen::Vector3d(p[0], p[1], p[2]));
  pose.translation = Eigen::Vector3d(p[3], p[4], p[5]);
  return pose;
}

// Residual norms of the active corners of view v (NaN for inactive ones or
// corners behind the camera).
std::vector<double> ResidualNorms(const CalibrationView& view, const CameraModel& camera,
                                  const Rigid3d& pose, const std::vector<char>& active) {
  std::vector<double> out(view.object_points_mm.size(), std::nan(""));
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (!active[i]) continue;
    const auto px = Project(camera, pose * view.object_points_mm[i]);
    if (px) out[i] = (*px - view.image_points_px[i]).norm();
  }
  return out;
}

void CompareWithOpenCv(const std::vector<CalibrationView>& views, const Active& active,
                       int width, int height, const CalibrationOptions& options,
                       CalibrationResult* r) {
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  for (std::size_t v = 0; v < views.size(); ++v) {
    if (!active.view[v]) continue;
    object.emplace_back();
    image.emplace_back();
    for (std::size_t i = 0; i < views[v].object_points_mm.size(); ++i) {
      if (!active.point[v][i]) continue;
      const auto& o = views[v].object_points_mm[i];
      const auto& p = views[v].image_points_px[i];
      object.back().emplace_back(static_cast<float>(o.x()), static_cast<float>(o.y()),
                                 static_cast<float>(o.z()));
      image.back().emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
    }
  }
  cv::Mat K = cv::Mat::eye(3, 3, CV_64F), dist;
  std::vector<cv::Mat> rvecs, tvecs;
  try {
    if (options.model == DistortionModel::kFisheye) {
      std::vector<std::vector<cv::Point3d>> o3(object.size());
      std::vector<std::vector<cv::Point2d>> i2(image.size());
      for (std::size_t v = 0; v < object.size(); ++v) {
        for (const auto& p : object[v]) o3[v].emplace_back(p.x, p.y, p.z);
        for (const auto& p : image[v]) i2[v].emplace_back(p.x, p.y);
      }
      dist = cv::Mat::zeros(1, 4, CV_64F);
      const double rms = cv::fisheye::calibrate(
          o3, i2, cv::Size(width, height), K, dist, rvecs, tvecs,
          cv::fisheye::CALIB_RECOMPUTE_EXTRINSIC | cv::fisheye::CALIB_FIX_SKEW);
      // cv::fisheye::calibrate returns the RMS per coordinate; ours is per point.
      r->opencv_rms_px = rms * std::sqrt(2.0);
    } else {
      int flags = 0;
      if (options.fix_k3) flags |= cv::CALIB_FIX_K3;
      if (options.zero_tangent) flags |= cv::CALIB_ZERO_TANGENT_DIST;
      if (options.fix_aspect_ratio) flags |= cv::CALIB_FIX_ASPECT_RATIO;
      if (options.fix_principal_point) flags |= cv::CALIB_FIX_PRINCIPAL_POINT;
      dist = cv::Mat::zeros(1, 5, CV_64F);
      r->opencv_rms_px = cv::calibrateCamera(object, image, cv::Size(width, height), K,
                                             dist, rvecs, tvecs, flags);
    }
  } catch (const cv::Exception&) {
    r->opencv_rms_px =
        -1.0;  // OpenCV failed where we did not; the report says "not available"
    return;
  }
  CameraModel& c = r->opencv_camera;
  c.name = "opencv";
  c.width_px = width;
  c.height_px = height;
  c.fx_px = K.at<double>(0, 0);
  c.fy_px = K.at<double>(1, 1);
  c.cx_px = K.at<double>(0, 2);
  c.cy_px = K.at<double>(1, 2);
  c.distortion_model = options.model;
  c.num_distortion = static_cast<int>(dist.total());
  for (int i = 0; i < c.num_distortion; ++i) c.distortion[i] = dist.at<double>(i);
}

CalibrationStatus Fail(CalibrationResult* r, CalibrationStatus s,
                       const std::string& why) {
  r->status = s;
  r->message = why;
  return s;
}

}  // namespace

bool CalibrationOptions::Validate(std::string* error) const {
  std::string why;
  if (model != DistortionModel::kRadTan && model != DistortionModel::kFisheye)
    why = "model: radtan or fisheye";
  else if (model == DistortionModel::kFisheye && (fix_k3 || zero_tangent))
    why = "fix_k3 / zero_tangent: the fisheye model has neither";
  else if (max_iterations < 1)
    why = "max_iterations: must be at least 1";
  else if (!(huber_px >= 0.0) || !std::isfinite(huber_px))
    why = "huber_px: must be >= 0";
  else if (!(outlier_sigma >= 0.0) || !std::isfinite(outlier_sigma) ||
           (outlier_sigma > 0.0 && outlier_sigma < 2.0))
    why = "outlier_sigma: 0 (off) or at least 2";
  else if (!(view_outlier_ratio > 1.0) || !std::isfinite(view_outlier_ratio))
    why = "view_outlier_ratio: must be above 1";
  if (!why.empty() && error) *error = why;
  return why.empty();
}

namespace {

// The views' shapes and values, before anything is solved.
bool CheckViews(const std::vector<CalibrationView>& views, int width, int height,
                const CalibrationOptions& options, CalibrationResult* r) {
  std::string why;
  if (!options.Validate(&why)) {
    Fail(r, CalibrationStatus::kInvalidOptions, why);
    return false;
  }
  if (views.size() < 3) {
    Fail(r, CalibrationStatus::kTooFewViews,
         "calibration needs at least 3 views with the target, got " +
             std::to_string(views.size()));
    return false;
  }
  if (width <= 0 || height <= 0) {
    Fail(r, CalibrationStatus::kInvalidInput, "image size must be positive");
    return false;
  }
  for (const auto& view : views) {
    if (view.object_points_mm.size() != view.image_points_px.size() ||
        view.object_points_mm.size() < 4) {
      Fail(r, CalibrationStatus::kInvalidInput,
           "view '" + view.name + "': needs at least 4 corners with object points");
      return false;
    }
    for (std::size_t i = 0; i < view.object_points_mm.size(); ++i)
      if (!view.object_points_mm[i].allFinite() || !view.image_points_px[i].allFinite()) {
        Fail(r, CalibrationStatus::kNonFiniteInput,
             "view '" + view.name + "': non-finite corner");
        return false;
      }
  }
  return true;
}

// The outlier rule on one round's residual norms: corners beyond
// outlier_sigma robust sigmas, then views left with too few corners or
// above view_outlier_ratio x the median view RMS. *dropped: whether it
// dropped anything; false (with r's status) when fewer than 3 views remain.
bool ApplyOutlierRule(const std::vector<CalibrationView>& views,
                      const std::vector<std::vector<double>>& norms,
                      const CalibrationOptions& options, Active* active,
                      CalibrationResult* r, bool* dropped) {
  *dropped = false;
  const double limit = options.outlier_sigma * r->corner_sigma_px;
  for (std::size_t v = 0; v < views.size(); ++v) {
    if (!active->view[v]) continue;
    for (std::size_t i = 0; i < norms[v].size(); ++i)
      if (active->point[v][i] && norms[v][i] > limit) {
        active->point[v][i] = 0;
        r->rejected_corners.push_back(
            {static_cast<int>(v), static_cast<int>(i), norms[v][i]});
        *dropped = true;
      }
  }
  std::vector<double> view_rms(views.size(), 0.0), kept;
  for (std::size_t v = 0; v < views.size(); ++v) {
    if (!active->view[v]) continue;
    double sq = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < norms[v].size(); ++i)
      if (active->point[v][i]) {
        sq += norms[v][i] * norms[v][i];
        ++n;
      }
    view_rms[v] = n > 0 ? std::sqrt(sq / n) : 0.0;
    if (n < 4) {  // too few corners left to hold a pose
      active->view[v] = 0;
      r->rejected_views.push_back({static_cast<int>(v), view_rms[v]});
      *dropped = true;
      continue;
    }
    kept.push_back(view_rms[v]);
  }
  const double view_limit = options.view_outlier_ratio * Median(kept);
  for (std::size_t v = 0; v < views.size(); ++v)
    if (active->view[v] && view_rms[v] > view_limit) {
      active->view[v] = 0;
      r->rejected_views.push_back({static_cast<int>(v), view_rms[v]});
      *dropped = true;
    }
  if (std::count(active->view.begin(), active->view.end(), 1) < 3) {
    Fail(r, CalibrationStatus::kTooFewViews,
         "fewer than 3 views are left after the outlier rule");
    return false;
  }
  return true;
}

// Solves, then applies the outlier rule and solves again until it drops
// nothing. *problem is the last round's (the covariance's).
bool SolveWithOutlierRule(const std::vector<CalibrationView>& views, int width,
                          int height, const CalibrationOptions& options, State* s,
                          Active* active, std::unique_ptr<ceres::Problem>* problem,
                          int* num_residuals, CalibrationResult* r) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.max_num_iterations = options.max_iterations;
  ApplyTolerances(kCalibrationTolerances, &so);
  so.logging_type = ceres::SILENT;
  // Outlier rounds end when nothing is dropped; each drops at least one
  // corner or view, and the bound stops a pathological set early.
  constexpr int kMaxRounds = 10;
  std::string why;
  for (int round = 0;; ++round) {
    *problem = std::make_unique<ceres::Problem>();
    BuildProblem(views, options, *active, s, problem->get(), num_residuals);
    ceres::Solver::Summary summary;
    ceres::Solve(so, problem->get(), &summary);
    r->iterations += static_cast<int>(summary.iterations.size());
    r->termination =
        TerminationFromCeres(summary.termination_type, summary.IsSolutionUsable());
    r->termination_message = summary.message;
    if (!summary.IsSolutionUsable()) {
      Fail(r, CalibrationStatus::kSolverFailed, "Ceres: " + summary.message);
      return false;
    }
    const CameraModel camera = ToCamera(*s, options, width, height);
    if (!camera.Validate(&why)) {
      Fail(r, CalibrationStatus::kSolverFailed, "calibration diverged: " + why);
      return false;
    }
    std::vector<std::vector<double>> norms(views.size());
    std::vector<double> all;
    for (std::size_t v = 0; v < views.size(); ++v) {
      if (!active->view[v]) continue;
      norms[v] = ResidualNorms(views[v], camera, PoseOf(s->poses[v]), active->point[v]);
      for (std::size_t i = 0; i < norms[v].size(); ++i) {
        if (!active->point[v][i]) continue;
        if (!std::isfinite(norms[v][i])) {
          Fail(r, CalibrationStatus::kSolverFailed,
               "view '" + views[v].name + "': a corner ends up behind the camera");
          return false;
        }
        all.push_back(norms[v][i]);
      }
    }
    r->corner_sigma_px = Median(all) / 1.1774;
    if (options.outlier_sigma <= 0.0 || round == kMaxRounds) return true;
    bool dropped = false;
    if (!ApplyOutlierRule(views, norms, options, active, r, &dropped)) return false;
    if (!dropped) return true;
  }
}

// The used views' poses and residuals; the sum of squared residuals.
double CollectResiduals(const std::vector<CalibrationView>& views, const Active& active,
                        const State& s, CalibrationResult* r) {
  double total_sq = 0.0;
  int total_points = 0;
  for (std::size_t v = 0; v < views.size(); ++v) {
    if (!active.view[v]) continue;
    const Rigid3d pose = PoseOf(s.poses[v]);
    r->used_views.push_back(static_cast<int>(v));
    r->cam_from_target.push_back(pose);
    r->used_points.emplace_back();
    r->residuals_px.emplace_back();
    double sq = 0.0;
    for (std::size_t i = 0; i < views[v].object_points_mm.size(); ++i) {
      if (!active.point[v][i]) continue;
      const Eigen::Vector2d e = *Project(r->camera, pose * views[v].object_points_mm[i]) -
                                views[v].image_points_px[i];
      r->used_points.back().push_back(static_cast<int>(i));
      r->residuals_px.back().push_back(e);
      sq += e.squaredNorm();
    }
    r->per_view_rms_px.push_back(std::sqrt(sq / r->used_points.back().size()));
    total_sq += sq;
    total_points += static_cast<int>(r->used_points.back().size());
  }
  r->rms_px = std::sqrt(total_sq / total_points);
  return total_sq;
}

// Parameter covariance: (J^T J)^-1 of the intrinsic blocks with the poses
// marginalised, scaled by the residual variance with the free parameters
// counted; the whole state's for the projection-uncertainty map.
void ParameterCovariance(const CalibrationOptions& options, const State& s,
                         ceres::Problem* problem, int num_residuals, double total_sq,
                         CalibrationResult* r) {
  const int nd = NumDistortion(options.model);
  const int np = 4 + nd;
  r->parameter_names = {"fx", "fy", "cx", "cy"};
  if (options.model == DistortionModel::kFisheye)
    r->parameter_names.insert(r->parameter_names.end(), {"k1", "k2", "k3", "k4"});
  else
    r->parameter_names.insert(r->parameter_names.end(), {"k1", "k2", "p1", "p2", "k3"});
  const int free_params = np -
                          static_cast<int>(FixedIntrinsics(options).size() +
                                           FixedDistortion(options).size()) +
                          6 * static_cast<int>(r->used_views.size());
  if (num_residuals > free_params) {
    // Every block of the state (intrinsics, distortion, each kept view's
    // pose), for the projection-uncertainty map; the intrinsic corner of it
    // gives the parameter sigmas. A dense SVD of the whole state grows with
    // the cube of the views; beyond kMaxViewsForStateCovariance (a long video
    // at stride 1) only the intrinsic blocks are taken, by sparse QR.
    constexpr std::size_t kMaxViewsForStateCovariance = 150;
    const bool whole_state = r->used_views.size() <= kMaxViewsForStateCovariance;
    ceres::Covariance::Options co;
    if (whole_state) {
      co.algorithm_type = ceres::DENSE_SVD;
      co.null_space_rank = -1;
    } else {
      co.algorithm_type = ceres::SPARSE_QR;
      r->covariance_note =
          "the projection-uncertainty map needs the covariance of every view's pose, not "
          "computed for "
          "more than " +
          std::to_string(kMaxViewsForStateCovariance) + " views (" +
          std::to_string(r->used_views.size()) +
          " here; a larger --frame-stride gives fewer)";
    }
    ceres::Covariance covariance(co);
    std::vector<const double*> block = {s.intrinsics.data(), s.distortion.data()};
    std::vector<int> size = {4, nd}, offset = {0, 4};
    for (int v : whole_state ? r->used_views : std::vector<int>{}) {
      offset.push_back(offset.back() + size.back());
      block.push_back(s.poses[v].data());
      size.push_back(6);
    }
    const int n = offset.back() + size.back();
    std::vector<std::pair<const double*, const double*>> pairs;
    for (std::size_t a = 0; a < block.size(); ++a)
      for (std::size_t b = a; b < block.size(); ++b)
        pairs.emplace_back(block[a], block[b]);
    if (covariance.Compute(pairs, problem)) {
      Eigen::MatrixXd C(n, n);
      std::vector<double> buffer;
      for (std::size_t a = 0; a < block.size(); ++a)
        for (std::size_t b = a; b < block.size(); ++b) {
          buffer.resize(size[a] * size[b]);
          covariance.GetCovarianceBlock(block[a], block[b], buffer.data());
          for (int i = 0; i < size[a]; ++i)
            for (int k = 0; k < size[b]; ++k)
              C(offset[a] + i, offset[b] + k) = C(offset[b] + k, offset[a] + i) =
                  buffer[size[b] * i + k];
        }
      if (options.fix_aspect_ratio) {  // fy is fx
        C.row(1) = C.row(0);
        C.col(1) = C.col(0);
      }
      const double s2 = total_sq / (num_residuals - free_params);
      if (whole_state) r->state_covariance = C * s2;
      r->parameter_covariance = C.topLeftCorner(np, np) * s2;
      for (int i = 0; i < np; ++i)
        r->parameter_sigma.push_back(
            std::sqrt(std::max(0.0, r->parameter_covariance(i, i))));
    } else if (r->covariance_note.empty()) {
      r->covariance_note =
          "the covariance could not be computed (rank deficient Jacobian)";
    }
  }
}

}  // namespace

CalibrationResult CalibrateCamera(const std::vector<CalibrationView>& views, int width,
                                  int height, const CalibrationOptions& options) {
  CalibrationResult r;
  if (!CheckViews(views, width, height, options, &r)) return r;
  State s;
  const std::string why = Initialise(views, width, height, options, &s);
  if (!why.empty()) {
    Fail(&r, CalibrationStatus::kDegenerate, why);
    return r;
  }
  Active active;
  active.view.assign(views.size(), 1);
  for (const auto& view : views)
    active.point.emplace_back(view.object_points_mm.size(), 1);
  std::unique_ptr<ceres::Problem> problem;
  int num_residuals = 0;
  if (!SolveWithOutlierRule(views, width, height, options, &s, &active, &problem,
                            &num_residuals, &r))
    return r;
  r.camera = ToCamera(s, options, width, height);
  const double total_sq = CollectResiduals(views, active, s, &r);
  ParameterCovariance(options, s, problem.get(), num_residuals, total_sq, &r);
  if (options.compare_with_opencv)
    CompareWithOpenCv(views, active, width, height, options, &r);
  r.status = CalibrationStatus::kOk;
  return r;
}

namespace internal {

CrossValidation CrossValidateViews(
    const std::vector<CalibrationView>& views, int folds,
    const std::function<FoldFit(const std::vector<CalibrationView>& train)>& fit) {
  CrossValidation cv;
  cv.folds = folds;
  if (folds < 2 || static_cast<std::size_t>(folds) > views.size()) {
    cv.message = "folds must be in [2, number of views]";
    return cv;
  }
  double train_sq = 0.0, test_sq = 0.0;
  long train_n = 0, test_n = 0;
  for (int f = 0; f < folds; ++f) {
    std::vector<CalibrationView> train, test;
    for (std::size_t i = 0; i < views.size(); ++i)
      (static_cast<int>(i % folds) == f ? test : train).push_back(views[i]);
    const FoldFit r = fit(train);
    if (!r.ok) {
      cv.message = "fold " + std::to_string(f + 1) + ": " + r.message;
      return cv;
    }
    cv.train_rms_px.push_back(r.rms_px);
    train_sq += r.rms_px * r.rms_px * r.points;
    train_n += r.points;
    const PosedViews posed = PoseViewsWithCamera(r.camera, test);
    if (!posed.ok) {
      cv.message = "fold " + std::to_string(f + 1) + ", " + posed.message;
      return cv;
    }
    cv.test_rms_px.push_back(posed.rms_px);
    test_sq += posed.sum_sq_px;
    test_n += posed.points;
  }
  cv.train_rms_px_all = std::sqrt(train_sq / train_n);
  cv.test_rms_px_all = std::sqrt(test_sq / test_n);
  cv.ok = true;
  return cv;
}

}  // namespace internal

PosedViews PoseViewsWithCamera(const CameraModel& camera,
                               const std::vector<CalibrationView>& views) {
  PosedViews out;
  PoseEstimatorOptions pose_options;
  pose_options.consistency_gate_sigmas = 0.0;  // the camera's error is what is measured
  pose_options.compute_covariance = false;
  for (const auto& v : views) {
    const PoseEstimate e =
        EstimatePose(camera, v.object_points_mm, v.image_points_px, pose_options);
    if (!e.ok()) {
      out.message = "view '" + v.name + "': " + e.message;
      return out;
    }
    out.per_view_rms_px.push_back(e.best().rms_px);
    out.sum_sq_px += e.best().rms_px * e.best().rms_px * v.object_points_mm.size();
    out.points += static_cast<long>(v.object_points_mm.size());
  }
  if (out.points == 0) {
    out.message = "no views to pose";
    return out;
  }
  out.rms_px = std::sqrt(out.sum_sq_px / out.points);
  out.ok = true;
  return out;
}

CrossValidation CrossValidateCalibration(const std::vector<CalibrationView>& views,
                                         int width, int height,
                                         const CalibrationOptions& options_in,
                                         int folds) {
  CalibrationOptions options = options_in;
  options.compare_with_opencv = false;
  return internal::CrossValidateViews(
      views, folds, [&](const std::vector<CalibrationView>& train) {
        const CalibrationResult r = CalibrateCamera(train, width, height, options);
        internal::FoldFit fit{r.ok(), r.message, r.camera, r.rms_px, 0};
        for (const auto& pts : r.used_points) fit.points += static_cast<long>(pts.size());
        return fit;
      });
}

}  // namespace dockbench::calib

#include "dockbench/calib/calibrate.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <cmath>
#include <opencv2/calib3d.hpp>

#include "dockbench/pose/estimate.h"

namespace dockbench {
namespace {

// Pixel residual of one corner. Blocks: intrinsics (fx, fy, cx, cy),
// distortion (k1, k2, p1, p2, k3), the view's pose (angle-axis, t in mm).
struct CornerResidual {
  Eigen::Vector3d object;
  Eigen::Vector2d observed;
  bool same_focal;

  template <typename T>
  bool operator()(const T* intrinsics, const T* distortion, const T* pose, T* residual) const {
    const T p[3] = {T(object.x()), T(object.y()), T(object.z())};
    T x[3];
    ceres::AngleAxisRotatePoint(pose, p, x);
    for (int i = 0; i < 3; ++i) x[i] += pose[3 + i];
    const T k[8] = {distortion[0], distortion[1], distortion[2], distortion[3], distortion[4], T(0), T(0), T(0)};
    T xd, yd;
    DistortRadTan(k, x[0] / x[2], x[1] / x[2], &xd, &yd);
    const T fy = same_focal ? intrinsics[0] : intrinsics[1];
    residual[0] = intrinsics[0] * xd + intrinsics[2] - observed.x();
    residual[1] = fy * yd + intrinsics[3] - observed.y();
    return true;
  }
};

PoseStatus Fail(CalibrationResult* r, PoseStatus s, const std::string& why) {
  r->status = s;
  r->message = why;
  return s;
}

}  // namespace

bool CalibrationOptions::Validate(std::string* error) const {
  if (max_iterations < 1) {
    if (error) *error = "max_iterations: must be at least 1";
    return false;
  }
  return true;
}

CalibrationResult CalibrateCamera(const std::vector<CalibrationView>& views, int width, int height,
                                  const CalibrationOptions& options) {
  CalibrationResult r;
  std::string why;
  if (!options.Validate(&why)) {
    Fail(&r, PoseStatus::kInvalidOptions, why);
    return r;
  }
  if (views.size() < 3) {
    Fail(&r, PoseStatus::kTooFewPoints,
         "calibration needs at least 3 views with the target, got " + std::to_string(views.size()));
    return r;
  }
  if (width <= 0 || height <= 0) {
    Fail(&r, PoseStatus::kInvalidInput, "image size must be positive");
    return r;
  }
  std::vector<std::vector<cv::Point3f>> object(views.size());
  std::vector<std::vector<cv::Point2f>> image(views.size());
  for (std::size_t v = 0; v < views.size(); ++v) {
    if (views[v].object_points_mm.size() != views[v].image_points_px.size() ||
        views[v].object_points_mm.size() < 4) {
      Fail(&r, PoseStatus::kInvalidInput, "view '" + views[v].name + "': needs at least 4 corners with object points");
      return r;
    }
    for (std::size_t i = 0; i < views[v].object_points_mm.size(); ++i) {
      const auto& o = views[v].object_points_mm[i];
      const auto& p = views[v].image_points_px[i];
      if (!o.allFinite() || !p.allFinite()) {
        Fail(&r, PoseStatus::kNonFiniteInput, "view '" + views[v].name + "': non-finite corner");
        return r;
      }
      object[v].emplace_back(static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z()));
      image[v].emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
    }
  }
  int flags = 0;
  if (options.fix_k3) flags |= cv::CALIB_FIX_K3;
  if (options.zero_tangent) flags |= cv::CALIB_ZERO_TANGENT_DIST;
  cv::Mat K = cv::Mat::eye(3, 3, CV_64F), dist = cv::Mat::zeros(1, 5, CV_64F);
  if (options.fix_aspect_ratio) flags |= cv::CALIB_FIX_ASPECT_RATIO;
  std::vector<cv::Mat> rvecs, tvecs;
  try {
    r.opencv_rms_px = cv::calibrateCamera(object, image, cv::Size(width, height), K, dist, rvecs, tvecs, flags);
  } catch (const cv::Exception& e) {
    Fail(&r, PoseStatus::kNoSolution, std::string("OpenCV calibrateCamera: ") + e.what());
    return r;
  }
  double intrinsics[4] = {K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 2), K.at<double>(1, 2)};
  double distortion[5];
  for (int i = 0; i < 5; ++i) distortion[i] = dist.at<double>(i);
  std::vector<std::array<double, 6>> poses(views.size());
  for (std::size_t v = 0; v < views.size(); ++v)
    for (int i = 0; i < 3; ++i) {
      poses[v][i] = rvecs[v].at<double>(i);
      poses[v][3 + i] = tvecs[v].at<double>(i);
    }

  ceres::Problem problem;
  int num_residuals = 0;
  for (std::size_t v = 0; v < views.size(); ++v)
    for (std::size_t i = 0; i < views[v].object_points_mm.size(); ++i) {
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<CornerResidual, 2, 4, 5, 6>(
              new CornerResidual{views[v].object_points_mm[i], views[v].image_points_px[i], options.fix_aspect_ratio}),
          nullptr, intrinsics, distortion, poses[v].data());
      num_residuals += 2;
    }
  std::vector<int> fixed_intrinsics, fixed_distortion;
  if (options.fix_aspect_ratio) fixed_intrinsics.push_back(1);
  if (options.zero_tangent) fixed_distortion.insert(fixed_distortion.end(), {2, 3});
  if (options.fix_k3) fixed_distortion.push_back(4);
  if (!fixed_intrinsics.empty()) problem.SetManifold(intrinsics, new ceres::SubsetManifold(4, fixed_intrinsics));
  if (!fixed_distortion.empty()) problem.SetManifold(distortion, new ceres::SubsetManifold(5, fixed_distortion));
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = 1e-15;
  so.gradient_tolerance = 1e-15;
  so.parameter_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  r.iterations = static_cast<int>(summary.iterations.size());
  r.termination = summary.message;
  if (!summary.IsSolutionUsable()) {
    Fail(&r, PoseStatus::kNoSolution, "Ceres: " + summary.message);
    return r;
  }
  if (options.fix_aspect_ratio) intrinsics[1] = intrinsics[0];

  r.camera.name = "calibrated";
  r.camera.width_px = width;
  r.camera.height_px = height;
  r.camera.fx_px = intrinsics[0];
  r.camera.fy_px = intrinsics[1];
  r.camera.cx_px = intrinsics[2];
  r.camera.cy_px = intrinsics[3];
  r.camera.distortion_model = DistortionModel::kRadTan;
  r.camera.num_distortion = 5;
  for (int i = 0; i < 5; ++i) r.camera.distortion[i] = distortion[i];
  if (!r.camera.Validate(&why)) {
    Fail(&r, PoseStatus::kNoSolution, "calibration diverged: " + why);
    return r;
  }
  double total_sq = 0.0;
  int total_points = 0;
  for (std::size_t v = 0; v < views.size(); ++v) {
    Rigid3d pose;
    pose.rotation = RotationFromAngleAxis(Eigen::Vector3d(poses[v][0], poses[v][1], poses[v][2]));
    pose.translation = Eigen::Vector3d(poses[v][3], poses[v][4], poses[v][5]);
    r.cam_from_target.push_back(pose);
    double sq = 0.0;
    for (std::size_t i = 0; i < views[v].object_points_mm.size(); ++i) {
      const auto px = Project(r.camera, pose * views[v].object_points_mm[i]);
      if (!px) {
        Fail(&r, PoseStatus::kNoSolution, "view '" + views[v].name + "': a corner ends up behind the camera");
        return r;
      }
      sq += (*px - views[v].image_points_px[i]).squaredNorm();
    }
    r.per_view_rms_px.push_back(std::sqrt(sq / views[v].object_points_mm.size()));
    total_sq += sq;
    total_points += static_cast<int>(views[v].object_points_mm.size());
  }
  r.rms_px = std::sqrt(total_sq / total_points);

  // Parameter sigmas: covariance of the intrinsic blocks, scaled by the
  // residual variance with the free parameters counted.
  const int free_params = 4 - static_cast<int>(fixed_intrinsics.size()) + 5 -
                          static_cast<int>(fixed_distortion.size()) + 6 * static_cast<int>(views.size());
  if (num_residuals > free_params) {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;
    ceres::Covariance covariance(co);
    std::vector<std::pair<const double*, const double*>> blocks = {{intrinsics, intrinsics}, {distortion, distortion}};
    if (covariance.Compute(blocks, &problem)) {
      double ci[16], cd[25];
      covariance.GetCovarianceBlock(intrinsics, intrinsics, ci);
      covariance.GetCovarianceBlock(distortion, distortion, cd);
      const double s2 = total_sq / (num_residuals - free_params);
      for (int i = 0; i < 4; ++i) r.parameter_sigma.push_back(std::sqrt(std::max(0.0, ci[5 * i] * s2)));
      for (int i = 0; i < 5; ++i) r.parameter_sigma.push_back(std::sqrt(std::max(0.0, cd[6 * i] * s2)));
      if (options.fix_aspect_ratio) r.parameter_sigma[1] = r.parameter_sigma[0];
    }
  }
  r.status = PoseStatus::kOk;
  return r;
}

CrossValidation CrossValidateCalibration(const std::vector<CalibrationView>& views, int width, int height,
                                         const CalibrationOptions& options, int folds) {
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
    for (std::size_t i = 0; i < views.size(); ++i) (static_cast<int>(i % folds) == f ? test : train).push_back(views[i]);
    const CalibrationResult r = CalibrateCamera(train, width, height, options);
    if (!r.ok()) {
      cv.message = "fold " + std::to_string(f + 1) + ": " + r.message;
      return cv;
    }
    long n = 0;
    for (const auto& v : train) n += static_cast<long>(v.object_points_mm.size());
    cv.train_rms_px.push_back(r.rms_px);
    train_sq += r.rms_px * r.rms_px * n;
    train_n += n;
    double sq = 0.0;
    long m = 0;
    PoseEstimatorOptions pose_options;
    pose_options.compute_covariance = false;
    for (const auto& v : test) {
      const PoseEstimate e = EstimatePose(r.camera, v.object_points_mm, v.image_points_px, pose_options);
      if (!e.ok()) {
        cv.message = "fold " + std::to_string(f + 1) + ", view '" + v.name + "': " + e.message;
        return cv;
      }
      sq += e.best().rms_px * e.best().rms_px * v.object_points_mm.size();
      m += static_cast<long>(v.object_points_mm.size());
    }
    cv.test_rms_px.push_back(std::sqrt(sq / m));
    test_sq += sq;
    test_n += m;
  }
  cv.train_rms_px_all = std::sqrt(train_sq / train_n);
  cv.test_rms_px_all = std::sqrt(test_sq / test_n);
  cv.ok = true;
  return cv;
}

}  // namespace dockbench

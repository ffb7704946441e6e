#include "dockbench/peer/opencv_pnp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace dockbench::peer {

const char* OpenCvPnpMethodName(OpenCvPnpMethod method) {
  switch (method) {
    case OpenCvPnpMethod::kIterative:
      return "iterative";
    case OpenCvPnpMethod::kEpnp:
      return "epnp";
    case OpenCvPnpMethod::kSqpnp:
      return "sqpnp";
    case OpenCvPnpMethod::kIppe:
      return "ippe";
  }
  return "unknown";
}

std::optional<OpenCvPnpMethod> ParseOpenCvPnpMethod(const std::string& name) {
  if (name == "iterative") return OpenCvPnpMethod::kIterative;
  if (name == "epnp") return OpenCvPnpMethod::kEpnp;
  if (name == "sqpnp") return OpenCvPnpMethod::kSqpnp;
  if (name == "ippe") return OpenCvPnpMethod::kIppe;
  return std::nullopt;
}

OpenCvPnpResult SolveOpenCvPnp(const CameraModel& camera,
                               const std::vector<Eigen::Vector3d>& P,
                               const std::vector<Eigen::Vector2d>& pixels,
                               OpenCvPnpMethod method, bool refine_lm,
                               bool refine_all_solutions) {
  OpenCvPnpResult result;
  if (P.size() != pixels.size() || P.size() < 4) {
    result.status =
        P.size() != pixels.size() ? PoseStatus::kInvalidInput : PoseStatus::kTooFewPoints;
    result.message = "need at least 4 correspondences of equal count";
    return result;
  }
  cv::Mat K = (cv::Mat_<double>(3, 3) << camera.fx_px, camera.skew_px, camera.cx_px, 0,
               camera.fy_px, camera.cy_px, 0, 0, 1);
  cv::Mat dist;
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const auto& p : P) object.emplace_back(p.x(), p.y(), p.z());
  if (camera.distortion_model == DistortionModel::kFisheye) {
    for (const auto& px : pixels) {
      const UndistortResult u = Unproject(camera, px);
      if (!u.ok) {
        result.status = PoseStatus::kUndistortFailed;
        result.message = u.message;
        return result;
      }
      image.emplace_back(camera.fx_px * u.normalized.x() + camera.cx_px,
                         camera.fy_px * u.normalized.y() + camera.cy_px);
    }
  } else {
    for (const auto& px : pixels) image.emplace_back(px.x(), px.y());
    if (camera.distortion_model == DistortionModel::kRadTan &&
        camera.num_distortion > 0) {
      const int count = camera.num_distortion <= 4   ? 4
                        : camera.num_distortion <= 5 ? 5
                                                     : 8;
      dist = cv::Mat::zeros(1, count, CV_64F);
      for (int i = 0; i < camera.num_distortion; ++i)
        dist.at<double>(i) = camera.distortion[i];
    }
  }
  int flag = cv::SOLVEPNP_ITERATIVE;
  switch (method) {
    case OpenCvPnpMethod::kIterative:
      flag = cv::SOLVEPNP_ITERATIVE;
      break;
    case OpenCvPnpMethod::kEpnp:
      flag = cv::SOLVEPNP_EPNP;
      break;
    case OpenCvPnpMethod::kSqpnp:
      flag = cv::SOLVEPNP_SQPNP;
      break;
    case OpenCvPnpMethod::kIppe:
      flag = cv::SOLVEPNP_IPPE;
      break;
  }
  std::vector<cv::Mat> rvecs, tvecs;
  try {
    std::vector<double> errors;
    cv::solvePnPGeneric(object, image, K, dist, rvecs, tvecs, false,
                        static_cast<cv::SolvePnPMethod>(flag), cv::noArray(),
                        cv::noArray(), errors);
    // As cv::solvePnP + cv::solvePnPRefineLM: refine the best solution only.
    if (refine_lm && !rvecs.empty()) {
      const std::size_t best = static_cast<std::size_t>(
          std::min_element(errors.begin(), errors.end()) - errors.begin());
      for (std::size_t i = 0; i < rvecs.size(); ++i)
        if (i == best || refine_all_solutions)
          cv::solvePnPRefineLM(object, image, K, dist, rvecs[i], tvecs[i]);
    }
  } catch (const cv::Exception& e) {
    result.status = PoseStatus::kNoSolution;
    result.message = std::string("OpenCV: ") + e.what();
    return result;
  }
  std::vector<std::pair<double, Rigid3d>> solutions;
  for (std::size_t i = 0; i < rvecs.size(); ++i) {
    cv::Mat R_cv;
    cv::Rodrigues(rvecs[i], R_cv);
    Rigid3d pose;
    cv::cv2eigen(R_cv, pose.rotation);
    Eigen::Vector3d t;
    cv::cv2eigen(tvecs[i], t);
    pose.translation = t;
    if (!pose.AllFinite()) continue;
    std::vector<cv::Point2d> projected;
    cv::projectPoints(object, rvecs[i], tvecs[i], K, dist, projected);
    double sum_sq = 0.0;
    for (std::size_t k = 0; k < projected.size(); ++k) {
      const cv::Point2d d = projected[k] - image[k];
      sum_sq += d.dot(d);
    }
    const double rms = std::sqrt(sum_sq / static_cast<double>(projected.size()));
    if (!std::isfinite(rms)) continue;
    solutions.emplace_back(rms, pose);
  }
  std::sort(solutions.begin(), solutions.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& s : solutions) {
    PoseCandidateResult c;
    c.cam_from_station = s.second;
    c.rms_px = s.first;
    c.cost = std::numeric_limits<double>::quiet_NaN();
    c.origin = std::string("opencv-") + OpenCvPnpMethodName(method);
    result.candidates.push_back(std::move(c));
  }
  if (result.candidates.empty()) {
    result.status = PoseStatus::kNoSolution;
    result.message = "OpenCV returned no finite solution";
    return result;
  }
  result.status = PoseStatus::kOk;
  return result;
}

io::PoseRecord PoseRecordFromOpenCv(const std::string& frame, const std::vector<int>& ids,
                                    const std::string& solver,
                                    const OpenCvPnpResult& result) {
  io::PoseRecord r = io::PoseRecordOf(frame, ids, solver, result.status, result.message);
  r.has_cost = false;
  r.candidates = result.candidates;
  return r;
}

}  // namespace dockbench::peer

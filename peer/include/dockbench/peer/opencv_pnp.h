// OpenCV's solvePnP family on the same input, for side-by-side comparison:
// the peer library (dockbench::peer), the one place where dockbench poses
// meet OpenCV rvec/tvec and the only one linking OpenCV's calib3d for poses.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "dockbench/io/pose_writer.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/candidate.h"
#include "dockbench/pose/rigid3.h"
#include "dockbench/pose/status.h"

namespace dockbench::peer {

enum class OpenCvPnpMethod { kIterative, kEpnp, kSqpnp, kIppe };

// "iterative", "epnp", "sqpnp", "ippe".
const char* OpenCvPnpMethodName(OpenCvPnpMethod method);
std::optional<OpenCvPnpMethod> ParseOpenCvPnpMethod(const std::string& name);

struct OpenCvPnpResult {
  PoseStatus status = PoseStatus::kNoSolution;
  std::string message;
  // Lowest RMS first: the pose and its RMS reprojection error (OpenCV's
  // projection); no cost or residuals.
  std::vector<PoseCandidateResult> candidates;
  bool ok() const { return status == PoseStatus::kOk; }
  const PoseCandidateResult& best() const { return candidates.front(); }
};

// cv::solvePnPGeneric with the given method (all solutions, e.g. both of
// IPPE's), then optionally cv::solvePnPRefineLM on the best one, as
// cv::solvePnP followed by cv::solvePnPRefineLM does; with
// refine_all_solutions, every solution (like-for-like with dockbench's refined
// candidate set). A fisheye camera's pixels are first
// mapped through dockbench's model to an equivalent pinhole image.
// OpenCV exceptions (e.g. IPPE on non-planar points) become a status; a
// non-finite solution is dropped, never returned.
OpenCvPnpResult SolveOpenCvPnp(const CameraModel& camera,
                               const std::vector<Eigen::Vector3d>& points_in_station_mm,
                               const std::vector<Eigen::Vector2d>& pixels,
                               OpenCvPnpMethod method, bool refine_lm,
                               bool refine_all_solutions = false);

// What `dockbench pose` prints for it (pose_writer.h): the solutions with
// their RMS; no cost, residuals or covariance.
io::PoseRecord PoseRecordFromOpenCv(const std::string& frame, const std::vector<int>& ids,
                                    const std::string& solver,
                                    const OpenCvPnpResult& result);

}  // namespace dockbench::peer

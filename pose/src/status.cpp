#include "dockbench/pose/status.h"

namespace dockbench {

const char* PoseStatusName(PoseStatus status) {
  switch (status) {
    case PoseStatus::kOk:
      return "ok";
    case PoseStatus::kTooFewPoints:
      return "too_few_points";
    case PoseStatus::kDegenerate:
      return "degenerate";
    case PoseStatus::kNonFiniteInput:
      return "non_finite_input";
    case PoseStatus::kNoSolution:
      return "no_solution";
    case PoseStatus::kInvalidOptions:
      return "invalid_options";
    case PoseStatus::kUndistortFailed:
      return "undistort_failed";
    case PoseStatus::kInvalidInput:
      return "invalid_input";
    case PoseStatus::kInconsistentFit:
      return "inconsistent_fit";
  }
  return "unknown";
}

}  // namespace dockbench

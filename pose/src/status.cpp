#include "dockbench/pose/status.h"

#include "dockbench/pose/termination.h"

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

const char* TerminationName(Termination termination) {
  switch (termination) {
    case Termination::kNotRun:
      return "not_run";
    case Termination::kConverged:
      return "converged";
    case Termination::kIterationLimit:
      return "iteration_limit";
    case Termination::kFailed:
      return "failed";
  }
  return "unknown";
}

}  // namespace dockbench

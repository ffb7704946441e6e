#include "dockbench/pose/outcome.h"

namespace dockbench {

const char* OutcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::kOk:
      return "ok";
    case Outcome::kInvalidOptions:
      return "invalid_options";
    case Outcome::kInvalidInput:
      return "invalid_input";
    case Outcome::kNonFiniteInput:
      return "non_finite_input";
    case Outcome::kDegenerate:
      return "degenerate";
    case Outcome::kNoResult:
      return "no_result";
  }
  return "unknown";
}

Outcome OutcomeOf(PoseStatus status) {
  switch (status) {
    case PoseStatus::kOk:
      return Outcome::kOk;
    case PoseStatus::kDegenerate:
      return Outcome::kDegenerate;
    case PoseStatus::kNonFiniteInput:
      return Outcome::kNonFiniteInput;
    case PoseStatus::kInvalidOptions:
      return Outcome::kInvalidOptions;
    case PoseStatus::kUndistortFailed:  // a pixel the camera model has no ray for
    case PoseStatus::kInvalidInput:
      return Outcome::kInvalidInput;
    case PoseStatus::kTooFewPoints:
    case PoseStatus::kNoSolution:
    case PoseStatus::kInconsistentFit:
      return Outcome::kNoResult;
  }
  return Outcome::kNoResult;
}

Outcome OutcomeOf(PortStatus status) {
  switch (status) {
    case PortStatus::kOk:
      return Outcome::kOk;
    case PortStatus::kNotInWater:  // a point on the camera's side of the port
      return Outcome::kInvalidInput;
    case PortStatus::kMissesInterface:
    case PortStatus::kTotalInternalReflection:
    case PortStatus::kNoConvergence:
      return Outcome::kNoResult;
  }
  return Outcome::kNoResult;
}

}  // namespace dockbench

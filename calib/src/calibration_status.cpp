#include "dockbench/calib/calibration_status.h"

namespace dockbench::calib {

const char* CalibrationStatusName(CalibrationStatus status) {
  switch (status) {
    case CalibrationStatus::kOk:
      return "ok";
    case CalibrationStatus::kInvalidOptions:
      return "invalid_options";
    case CalibrationStatus::kInvalidInput:
      return "invalid_input";
    case CalibrationStatus::kNonFiniteInput:
      return "non_finite_input";
    case CalibrationStatus::kTooFewViews:
      return "too_few_views";
    case CalibrationStatus::kDegenerate:
      return "degenerate";
    case CalibrationStatus::kNoStartPose:
      return "no_start_pose";
    case CalibrationStatus::kSolverFailed:
      return "solver_failed";
  }
  return "unknown";
}

}  // namespace dockbench::calib

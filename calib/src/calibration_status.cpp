#include "dockbench/calib/calibration_status.h"

#include "dockbench/calib/view_set.h"
#include "dockbench/calib/water_calibration.h"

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

Outcome OutcomeOf(CalibrationStatus status) {
  switch (status) {
    case CalibrationStatus::kOk:
      return Outcome::kOk;
    case CalibrationStatus::kInvalidOptions:
      return Outcome::kInvalidOptions;
    case CalibrationStatus::kInvalidInput:
      return Outcome::kInvalidInput;
    case CalibrationStatus::kNonFiniteInput:
      return Outcome::kNonFiniteInput;
    case CalibrationStatus::kDegenerate:
      return Outcome::kDegenerate;
    case CalibrationStatus::kTooFewViews:
    case CalibrationStatus::kNoStartPose:
    case CalibrationStatus::kSolverFailed:
      return Outcome::kNoResult;
  }
  return Outcome::kNoResult;
}

Outcome OutcomeOf(ViewSetStatus status) {
  switch (status) {
    case ViewSetStatus::kOk:
      return Outcome::kOk;
    case ViewSetStatus::kCacheUnreadable:
    case ViewSetStatus::kNoImages:
    case ViewSetStatus::kUnreadableInput:
    case ViewSetStatus::kSizeMismatch:
    // Images without the target, or a target file that does not describe
    // the board (squares counted for inner corners): the input to change.
    case ViewSetStatus::kTooFewViews:
      return Outcome::kInvalidInput;
  }
  return Outcome::kNoResult;
}

Outcome OutcomeOf(WaterCalibrationStatus status) {
  switch (status) {
    case WaterCalibrationStatus::kOk:
      return Outcome::kOk;
    case WaterCalibrationStatus::kCrossValidationFailed:  // folds the views cannot make
      return Outcome::kInvalidOptions;
    case WaterCalibrationStatus::kMissingInput:
      return Outcome::kInvalidInput;
    case WaterCalibrationStatus::kPinholeFailed:
    case WaterCalibrationStatus::kRefractiveFailed:
    case WaterCalibrationStatus::kPinholeApproximationFailed:
      return Outcome::kNoResult;
  }
  return Outcome::kNoResult;
}

}  // namespace dockbench::calib

// How a calibration (calibrate.h, refractive.h) ended: the calibration's own
// vocabulary, not the pose solvers' (status.h).
#pragma once

#include "dockbench/pose/outcome.h"

namespace dockbench::calib {

enum class CalibrationStatus {
  kOk = 0,
  kInvalidOptions,  // the options failed Validate()
  kInvalidInput,    // inconsistent views or sizes, or a camera that already has a port
  kNonFiniteInput,  // NaN or Inf in a corner or an object point
  kTooFewViews,     // fewer views (or corners in a view) than the model needs, also
                    // after the outlier rule
  kDegenerate,      // the views do not constrain the model (e.g. all coplanar poses)
  kNoStartPose,     // refractive: a view cannot be posed through the starting port
  kSolverFailed,    // the solver failed, or its estimate diverged or left the
                    // physical range (a corner behind the camera, out of the water)
};

// "ok", "invalid_options", "invalid_input", "non_finite_input",
// "too_few_views", "degenerate", "no_start_pose", "solver_failed".
const char* CalibrationStatusName(CalibrationStatus status);
// Its shared outcome (pose/outcome.h).
Outcome OutcomeOf(CalibrationStatus status);

}  // namespace dockbench::calib

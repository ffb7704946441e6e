// Termination (termination.h) of a ceres::Solver summary. Needs Ceres's
// headers: for the sources of libraries that solve with Ceres, not for
// other public headers.
#pragma once

#include <ceres/types.h>

#include "dockbench/pose/termination.h"

namespace dockbench {

// usable: the summary's IsSolutionUsable(); an unusable result is a failure
// whatever the termination type says.
inline Termination TerminationFromCeres(ceres::TerminationType type, bool usable) {
  if (!usable) return Termination::kFailed;
  switch (type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS:
      return Termination::kConverged;
    case ceres::NO_CONVERGENCE:
      return Termination::kIterationLimit;
    default:
      return Termination::kFailed;
  }
}

}  // namespace dockbench

// Solver status: every solver in dockbench returns one of these instead of
// throwing, and never returns a non-finite pose together with kOk.
#pragma once

#include <string>

namespace dockbench {

enum class PoseStatus {
  kOk = 0,
  kTooFewPoints,     // fewer correspondences than the solver needs (4)
  kDegenerate,       // coincident / collinear points, or all bearings (nearly) equal
  kNonFiniteInput,   // NaN or Inf in the points or pixels
  kNoSolution,       // no candidate survived (e.g. all put points behind the camera)
  kInvalidOptions,   // the options failed Validate()
  kUndistortFailed,  // a pixel could not be mapped to a ray by the camera model
  kInvalidInput,     // inconsistent input (e.g. different numbers of points and pixels)
  kInconsistentFit,  // the best pose's residuals are too large for the pixel sigma
                     // (chi-square gate)
};

// Stable lower-case name, used in JSON/CSV output ("ok", "too_few_points", ...).
const char* PoseStatusName(PoseStatus status);

}  // namespace dockbench

// One pose a solver proposes for a frame, with what it costs: the shape every
// solver's candidate list has (EstimatePose, the OpenCV solvers, the lights
// pipeline), so writers and callers read one type.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dockbench/pose/rigid3.h"
#include "dockbench/pose/termination.h"

namespace dockbench {

struct PoseCandidateResult {
  Rigid3d cam_from_station;
  // As RefineResult::cost (half the sum of squared residuals, px^2, with the
  // loss and prior); NaN where the solver defines none (OpenCV's).
  double cost = 0.0;
  double rms_px = 0.0;
  std::vector<Eigen::Vector2d> residuals_px;  // empty where not computed (OpenCV's)
  int iterations = 0;
  Termination termination = Termination::kNotRun;
  std::string termination_message;  // as RefineResult's; "not refined" without refinement
  // "rpnp", "rpnp-flip" (mirror of an RPnP pose), "refined-flip" (mirror of
  // the best refined pose), or the OpenCV solver ("opencv-ippe", ...).
  std::string origin;
};

}  // namespace dockbench

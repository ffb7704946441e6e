// How an iterative solve ended: one vocabulary for every least-squares result
// in dockbench (pose refinement, calibration, refractive ports), with the
// solver's own words kept beside it for reports.
#pragma once

namespace dockbench {

enum class Termination {
  kNotRun,          // no iterations: refinement off, or the input refused
  kConverged,       // a function, gradient or step tolerance was met
  kIterationLimit,  // stopped at the iteration cap before converging
  kFailed,          // the solver gave up, or its result is not usable
};

// Stable lower-case name: "not_run", "converged", "iteration_limit", "failed".
const char* TerminationName(Termination termination);

}  // namespace dockbench

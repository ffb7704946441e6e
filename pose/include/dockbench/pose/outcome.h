// The outcomes every status of dockbench shares, whatever its module. Each
// module's status enum (PoseStatus, CalibrationStatus, DetectionStatus,
// MatchStatus, FrameStatus, ...) keeps its own reasons and printed names;
// OutcomeOf maps each of its values onto these, so that a caller (a front-
// end choosing an exit code, a vehicle's supervisor) can handle bad options,
// bad input and "no answer" alike without knowing every module.
#pragma once

#include "dockbench/pose/flat_port.h"
#include "dockbench/pose/status.h"

namespace dockbench {

enum class Outcome {
  kOk,
  kInvalidOptions,  // the options failed their Validate (or do not fit the input)
  kInvalidInput,    // inconsistent or unusable input: sizes, ids, an unreadable image
  kNonFiniteInput,  // NaN or Inf in the input
  kDegenerate,      // the input cannot determine the answer (collinear points, one view)
  kNoResult,        // sound input, no answer: the module's status says why
                    // (too few points, no lights, no convergence, ambiguous)
};

// "ok", "invalid_options", "invalid_input", "non_finite_input", "degenerate",
// "no_result": a module's status of one of the first five names maps to the
// outcome of that name (tests/workflow/outcome_test.cpp checks every module's).
const char* OutcomeName(Outcome outcome);

Outcome OutcomeOf(PoseStatus status);
Outcome OutcomeOf(PortStatus status);

}  // namespace dockbench

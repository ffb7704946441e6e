// The lights' statuses onto the shared outcomes (pose/outcome.h).
#include "dockbench/lights/detect.h"
#include "dockbench/lights/frame.h"
#include "dockbench/lights/match.h"

namespace dockbench::lights {

Outcome OutcomeOf(DetectionStatus status) {
  switch (status) {
    case DetectionStatus::kOk:
      return Outcome::kOk;
    case DetectionStatus::kInvalidOptions:
    case DetectionStatus::kInvalidRoi:  // a region of interest is an option
      return Outcome::kInvalidOptions;
    case DetectionStatus::kInvalidImage:
      return Outcome::kInvalidInput;
    case DetectionStatus::kNoLights:
    case DetectionStatus::kSaturated:
      return Outcome::kNoResult;
  }
  return Outcome::kNoResult;
}

Outcome OutcomeOf(MatchStatus status) {
  switch (status) {
    case MatchStatus::kOk:
      return Outcome::kOk;
    case MatchStatus::kInvalidInput:
      return Outcome::kInvalidInput;
    case MatchStatus::kAmbiguous:
    case MatchStatus::kPartialObservation:
    case MatchStatus::kNoConsistentAssignment:
    case MatchStatus::kUnseenLights:
    case MatchStatus::kUndecided:
      return Outcome::kNoResult;
  }
  return Outcome::kNoResult;
}

Outcome OutcomeOf(FrameStatus status) {
  switch (status) {
    case FrameStatus::kOk:
      return Outcome::kOk;
    case FrameStatus::kAmbiguous:
      return OutcomeOf(MatchStatus::kAmbiguous);
    case FrameStatus::kPartialObservation:
      return OutcomeOf(MatchStatus::kPartialObservation);
    case FrameStatus::kNoConsistentAssignment:
      return OutcomeOf(MatchStatus::kNoConsistentAssignment);
    case FrameStatus::kInvalidInput:
      return OutcomeOf(MatchStatus::kInvalidInput);
    case FrameStatus::kUnseenLights:
      return OutcomeOf(MatchStatus::kUnseenLights);
    case FrameStatus::kUndecided:
      return OutcomeOf(MatchStatus::kUndecided);
    case FrameStatus::kInvalidOptions:
      return OutcomeOf(DetectionStatus::kInvalidOptions);
    case FrameStatus::kInvalidImage:
      return OutcomeOf(DetectionStatus::kInvalidImage);
    case FrameStatus::kInvalidRoi:
      return OutcomeOf(DetectionStatus::kInvalidRoi);
    case FrameStatus::kNoLights:
      return OutcomeOf(DetectionStatus::kNoLights);
    case FrameStatus::kSaturated:
      return OutcomeOf(DetectionStatus::kSaturated);
  }
  return Outcome::kNoResult;
}

}  // namespace dockbench::lights

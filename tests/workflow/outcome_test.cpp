// The shared outcomes (pose/outcome.h) against every module's statuses: a
// status printed with an outcome's name has that outcome, only ok is ok,
// and every value has one.
#include "dockbench/pose/outcome.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "dockbench/calib/calibration_status.h"
#include "dockbench/calib/layout_bundle.h"
#include "dockbench/calib/view_set.h"
#include "dockbench/calib/water_calibration.h"
#include "dockbench/lights/frame.h"

namespace dockbench {
namespace {

const std::set<std::string> kSharedNames = {"ok", "invalid_options", "invalid_input",
                                            "non_finite_input", "degenerate"};

// Each value of E from 0 to last, with its printed name.
template <class E, class Name>
void ExpectEveryValueMapsByItsName(E last, Name name, const char* what) {
  for (int i = 0; i <= static_cast<int>(last); ++i) {
    const E value = static_cast<E>(i);
    const std::string printed = name(value);
    const Outcome outcome = OutcomeOf(value);
    EXPECT_NE(std::string(OutcomeName(outcome)), "unknown") << what << " " << printed;
    if (kSharedNames.count(printed)) {
      EXPECT_EQ(OutcomeName(outcome), printed) << what;
    }
    EXPECT_EQ(outcome == Outcome::kOk, printed == "ok") << what << " " << printed;
  }
}

TEST(Outcome, EveryModulesStatusesMapOntoTheSharedOutcomesByName) {
  ExpectEveryValueMapsByItsName(PoseStatus::kInconsistentFit, PoseStatusName, "pose");
  ExpectEveryValueMapsByItsName(PortStatus::kNoConvergence, PortStatusName, "port");
  ExpectEveryValueMapsByItsName(calib::CalibrationStatus::kSolverFailed,
                                calib::CalibrationStatusName, "calibration");
  ExpectEveryValueMapsByItsName(lights::DetectionStatus::kSaturated,
                                lights::DetectionStatusName, "detection");
  ExpectEveryValueMapsByItsName(lights::MatchStatus::kUnseenLights,
                                lights::MatchStatusName, "match");
  ExpectEveryValueMapsByItsName(lights::FrameStatus::kSaturated, lights::FrameStatusName,
                                "frame");
  ExpectEveryValueMapsByItsName(calib::LayoutFitStatus::kSingular,
                                calib::LayoutFitStatusName, "layout fit");
  // A frame's outcome is its detection's or its match's.
  EXPECT_EQ(lights::OutcomeOf(lights::FrameStatus::kInvalidImage),
            lights::OutcomeOf(lights::DetectionStatus::kInvalidImage));
  EXPECT_EQ(lights::OutcomeOf(lights::FrameStatus::kAmbiguous), Outcome::kNoResult);
  // The two without printed names.
  EXPECT_EQ(calib::OutcomeOf(calib::ViewSetStatus::kOk), Outcome::kOk);
  EXPECT_EQ(calib::OutcomeOf(calib::ViewSetStatus::kSizeMismatch),
            Outcome::kInvalidInput);
  EXPECT_EQ(calib::OutcomeOf(calib::WaterCalibrationStatus::kOk), Outcome::kOk);
  EXPECT_EQ(calib::OutcomeOf(calib::WaterCalibrationStatus::kMissingInput),
            Outcome::kInvalidInput);
}

}  // namespace
}  // namespace dockbench

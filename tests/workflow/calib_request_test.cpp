// The calibration job's option table (workflow/calib_request.h).
#include "dockbench/workflow/calib_request.h"

#include <gtest/gtest.h>

#include <set>

#include "option_table_check.h"

namespace dockbench::workflow {
namespace {

using Entry = OptionEntry<CalibOptions>;

TEST(CalibOptionTable, EachOptionHasOneFlagOneKeywordAndSetsItsField) {
  testing::ExpectEachEntrySetsItsFieldOnly(CalibOptionTable());
  // Every field of CalibOptions but `given`: 5 of detection, 12 of the
  // solver and its report.
  EXPECT_EQ(CalibOptionTable().size(), 17u);
}

TEST(CalibOptionTable, TheLibrariesGetEachOptionAndBadOnesAreNamed) {
  CalibOptions o;
  o.sector_based = true;
  o.subpix_window = 7;
  o.subpix_iterations = 12;
  o.subpix_epsilon = 1e-3;
  o.charuco_min_corners = 10;
  o.model = DistortionModel::kFisheye;
  o.fix_aspect_ratio = true;
  o.huber_px = 1.5;
  o.outlier_sigma = 5.0;
  o.view_outlier_ratio = 2.0;
  o.compare_with_opencv = false;
  o.folds = 4;
  o.uncertainty_step_px = 40.0;
  o.uncertainty_distance_m = 3.0;
  std::string error;
  ASSERT_TRUE(o.Validate(kTargetDetection | kCalibrationSolve, false, &error)) << error;
  const calib::DetectionOptions d = DetectionOptionsOf(o);
  EXPECT_TRUE(d.use_sector_based);
  EXPECT_EQ(d.subpix_half_window, 7);
  EXPECT_EQ(d.subpix_max_iterations, 12);
  EXPECT_EQ(d.subpix_epsilon, 1e-3);
  EXPECT_EQ(d.charuco_min_corners, 10);
  const calib::CalibrationOptions c = CalibrationOptionsOf(o);
  EXPECT_EQ(c.model, DistortionModel::kFisheye);
  EXPECT_TRUE(c.fix_aspect_ratio);
  EXPECT_EQ(c.huber_px, 1.5);
  EXPECT_EQ(c.outlier_sigma, 5.0);
  EXPECT_EQ(c.view_outlier_ratio, 2.0);
  EXPECT_FALSE(c.compare_with_opencv);
  const calib::PinholeReportOptions r = PinholeReportOptionsOf(o);
  EXPECT_EQ(r.folds, 4);
  EXPECT_EQ(r.uncertainty_step_px, 40.0);
  EXPECT_EQ(r.uncertainty_distance_mm, 3000.0);

  o = {};
  o.model = DistortionModel::kFisheye;
  o.zero_tangent = true;
  EXPECT_FALSE(o.Validate(kCalibrationSolve, false, &error));
  EXPECT_EQ(error, "--fix-k3 / --zero-tangent: the fisheye model has neither");
  o = {};
  o.folds = 1;
  EXPECT_FALSE(o.Validate(kCalibrationSolve, true, &error));
  EXPECT_EQ(error, "folds: 0 (off) or at least 2");
  o = {};
  o.uncertainty_step_px = 0.5;
  EXPECT_FALSE(o.Validate(kCalibrationSolve, false, &error));
  EXPECT_EQ(error, "--uncertainty-step: must be in [1, 1000] px");
  o = {};
  o.given = {"--subpix-window"};
  EXPECT_TRUE(o.Validate(kTargetDetection | kCalibrationSolve, true, &error)) << error;
  EXPECT_FALSE(o.Validate(kCalibrationSolve, true, &error));
  EXPECT_EQ(error.rfind("subpix_window: apply to finding the target", 0), 0u) << error;
  o = {};
  o.subpix_window = 0;
  EXPECT_FALSE(o.Validate(kTargetDetection | kCalibrationSolve, false, &error));
  EXPECT_EQ(error.rfind("detection options: ", 0), 0u) << error;
}

}  // namespace
}  // namespace dockbench::workflow

#include "dockbench/calib/water_calibration.h"

#include <gtest/gtest.h>

#include "dockbench/io/camera_io.h"
#include "test_data.h"

namespace dockbench::calib {
namespace {

const std::string kFixtures = DOCKBENCH_FIXTURES_DIR;

WaterReportInput Described(bool with_port) {
  WaterReportInput in;
  std::string error;
  const auto air =
      io::ReadCameraFile(kFixtures + "/calib/opencv-left/left_intrinsics.yml", &error);
  EXPECT_TRUE(air) << error;
  in.in_air = *air;
  if (with_port) {
    const auto port =
        io::ReadPortFile(kFixtures + "/ports/acrylic_20mm_sea.yaml", &error);
    EXPECT_TRUE(port) << error;
    in.port_description = *port;
  }
  return in;
}

// The prediction from air and a flat port alone: a longer focal length by
// about the water's index, the hand rule beside it, and the range table.
TEST(WaterCalibration, PredictionFromAirAndAFlatPort) {
  const WaterReportInput in = Described(true);
  const WaterCalibration w = PredictInWater(in, {});
  ASSERT_TRUE(w.ok()) << w.message;
  EXPECT_EQ(w.camera.name, "calib-water-predicted");
  const double ratio = w.camera.fx_px / in.in_air->fx_px;
  EXPECT_GT(ratio, 1.30);
  EXPECT_LT(ratio, 1.40);
  ASSERT_EQ(w.report.checks.size(), 2u);
  EXPECT_EQ(w.report.checks[1].name, "focal x water index");
  EXPECT_EQ(w.report.ranges.size(), 7u);  // the default ranges
  EXPECT_FALSE(w.pinhole);

  const WaterCalibration missing = PredictInWater(Described(false), {});
  EXPECT_EQ(missing.status, WaterCalibrationStatus::kMissingInput);
}

// With views: the pinhole model is the calibration of those views, and
// what cannot run says so with a status.
TEST(WaterCalibration, PinholeModelOnViewsAndItsFailures) {
  const CalibrationTarget board = test_data::OpenCvLeftBoard();
  const ViewSet views =
      DetectViewsInImages(kFixtures + "/calib/opencv-left", board, ViewSetOptions{});
  ASSERT_TRUE(views.ok()) << views.message;
  WaterCalibrationOptions options;
  options.refractive = false;
  options.pinhole_options.fix_aspect_ratio = true;
  const WaterCalibration w =
      CalibrateInWater(Described(true), views, board, DetectionOptions{}, options);
  ASSERT_TRUE(w.ok()) << w.message;
  ASSERT_TRUE(w.pinhole);
  EXPECT_EQ(w.camera.name, "calib-water-pinhole");
  const CalibrationResult direct = CalibrateCamera(
      views.views, views.width_px, views.height_px, options.pinhole_options);
  EXPECT_EQ(w.pinhole->rms_px, direct.rms_px);
  EXPECT_EQ(w.camera.fx_px, direct.camera.fx_px);
  ASSERT_TRUE(w.report.pinhole);
  EXPECT_EQ(w.report.pinhole->detections.size(), 13u);
  // The prediction and the hand rule scored on the views.
  ASSERT_FALSE(w.report.checks.empty());
  EXPECT_TRUE(w.report.checks.back().views_rms_px);

  options.pinhole_report.folds = 1;
  const WaterCalibration folds =
      CalibrateInWater(Described(true), views, board, DetectionOptions{}, options);
  EXPECT_EQ(folds.status, WaterCalibrationStatus::kCrossValidationFailed);
  EXPECT_FALSE(folds.message.empty());

  WaterReportInput no_air;
  options.refractive = true;
  const WaterCalibration refractive =
      CalibrateInWater(no_air, views, board, DetectionOptions{}, options);
  EXPECT_EQ(refractive.status, WaterCalibrationStatus::kMissingInput);
}

}  // namespace
}  // namespace dockbench::calib

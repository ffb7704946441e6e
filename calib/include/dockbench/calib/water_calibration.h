// The underwater calibration workflow behind `dockbench calib-water`, for any
// program: from detected water views (view_set.h), the in-air calibration and
// a port description, the models side by side (pinhole in water, flat- or
// dome-port refractive on the in-air intrinsics, the prediction from air and
// port alone), the checks of each prediction on the water views, and the
// pinhole approximation's error by range; or the prediction alone, without
// images. The result fills the report (water_report.h). Returns a status,
// never throws.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dockbench/calib/calibrate.h"
#include "dockbench/calib/refractive.h"
#include "dockbench/calib/report.h"
#include "dockbench/calib/view_set.h"
#include "dockbench/calib/water_report.h"

namespace dockbench::calib {

// The in-air tool's report of a pinhole calibration of these views:
// cross-validation (folds >= 2) and the projection-uncertainty map included.
struct PinholeReportOptions {
  std::string target_path, images_source;  // quoted by the report
  int folds = 0;                           // 0: no cross-validation
  double uncertainty_distance_mm = 0.0;    // 0: points at infinity
  double uncertainty_step_px = 20.0;
};
// False with *error (the cross-validation's message) when the folds cannot
// be made.
bool MakePinholeReportInput(const ViewSet& views, const CalibrationTarget& target,
                            const DetectionOptions& detection,
                            const CalibrationOptions& options,
                            const CalibrationResult& result,
                            const PinholeReportOptions& report_options,
                            CalibrationReportInput* out, std::string* error);

enum class WaterCalibrationStatus {
  kOk,
  kPinholeFailed,               // the pinhole model's solve failed
  kRefractiveFailed,            // the refractive model's solve failed
  kCrossValidationFailed,       // the folds could not be made
  kPinholeApproximationFailed,  // no pinhole fits the port camera over the ranges
  kMissingInput,                // a model needs what was not given (in-air, port)
};
// Its shared outcome (pose/outcome.h).
Outcome OutcomeOf(WaterCalibrationStatus status);

struct WaterCalibrationOptions {
  bool pinhole = true;     // calibrate a pinhole in water (model 1)
  bool refractive = true;  // calibrate the port on the in-air intrinsics (model 2)
  CalibrationOptions pinhole_options;
  PinholeReportOptions pinhole_report;
  // The refractive model: a dome's options when the port description is a
  // dome, else the flat port's (initial port from the description).
  RefractiveOptions flat_options;
  DomeRefractiveOptions dome_options;
  int folds = 0;  // k-fold cross-validation of the refractive model (0: off)
  // Ranges (mm) of the pinhole fit and the range table.
  std::vector<double> ranges_mm = {1000, 2000, 3000, 5000, 8000, 12000, 15000};
  std::vector<Eigen::Vector3d> landmarks_mm;  // the station the range table poses
};

struct WaterCalibration {
  WaterCalibrationStatus status = WaterCalibrationStatus::kOk;
  std::string message;
  // described: in_air, port_description and the paths, as given; the rest
  // filled here.
  WaterReportInput report;
  std::optional<CalibrationResult> pinhole;
  // What a user poses with: the refractive camera when that model ran, else
  // the pinhole in water, else (prediction) the predicted pinhole.
  CameraModel camera;
  bool ok() const { return status == WaterCalibrationStatus::kOk; }
};

// described.in_air is needed for the refractive model; described.port_description
// for the prediction and a dome.
WaterCalibration CalibrateInWater(const WaterReportInput& described, const ViewSet& views,
                                  const CalibrationTarget& target,
                                  const DetectionOptions& detection,
                                  const WaterCalibrationOptions& options);

// The prediction from the in-air calibration and the port description alone.
WaterCalibration PredictInWater(const WaterReportInput& described,
                                const WaterCalibrationOptions& options);

}  // namespace dockbench::calib

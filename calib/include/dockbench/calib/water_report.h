// The underwater calibration report: the models side by side (pinhole
// re-calibrated in water, flat- or dome-port refractive with the in-air intrinsics,
// the prediction from in-air intrinsics and a port description), their RMS,
// per-view RMS, parameter sigmas and cross-validated RMS, the prediction
// against the in-water pinhole and against the hand rule (focal x water
// index), and how wrong the best pinhole approximation of the port camera
// is by range, in px and in the pose of a docking station.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dockbench/calib/calibrate.h"
#include "dockbench/calib/compare.h"
#include "dockbench/calib/port_prediction.h"
#include "dockbench/calib/refractive.h"
#include "dockbench/calib/report.h"
#include "dockbench/io/camera_io.h"

namespace dockbench::calib {

struct PredictionCheck {
  std::string name;  // "predicted (port)", "focal x 1.333"
  CameraModel camera;
  ProjectionDifference vs_water;  // aligned by the best rotation; compared == 0 when
                                  // there is no water pinhole
  double rotation_deg = 0.0;
  // The water views posed with this camera fixed (PoseViewsWithCamera):
  // its RMS on the real corners, when there are views.
  std::optional<double> views_rms_px;
};

struct WaterReportInput {
  std::string air_path, port_path, layout_path;
  std::optional<CameraModel> in_air;
  std::optional<io::PortDescription> port_description;
  // Model 1, with the in-air tool's full report (written to pinhole/).
  std::optional<CalibrationReportInput> pinhole;
  // Model 2.
  std::optional<RefractiveResult> refractive;
  std::optional<CrossValidation> refractive_cv;
  std::vector<std::string> view_names;  // of the views the refractive model used
  // Model 3 and the checks of predictions.
  std::optional<EquivalentPinhole> predicted;
  std::vector<PredictionCheck> checks;
  // The port camera (refractive result, or the prediction's) against its
  // best pinhole, by range.
  std::string range_study_of;
  std::optional<EquivalentPinhole> best_pinhole;
  std::vector<RangeError> ranges;
};

std::string WaterReportJson(const WaterReportInput& in);
std::string WaterReportMarkdown(const WaterReportInput& in);

// With both models fitted: which one the camera file holds (the refractive
// one), which the held-out RMS (else the fit RMS) favours, and `warn` when
// the port model fits clearly worse than the pinhole (above 1.2 times its
// RMS and by more than 0.05 px: a port file of another housing, or of
// another medium). `text` is empty when only one model ran.
struct WaterModelVerdict {
  std::string text;
  bool warn = false;
};
WaterModelVerdict JudgeWaterModels(const WaterReportInput& in);
// report.md, report.json, and pinhole/ (the in-air tool's report of model 1)
// into out_dir, atomically.
bool WriteWaterReport(const std::string& out_dir, const WaterReportInput& in, bool plots,
                      std::string* error);
// The same files into an existing folder (a command's OutputSet staging folder).
bool FillWaterReport(const std::string& dir, const WaterReportInput& in, bool plots,
                     std::string* error);

}  // namespace dockbench::calib

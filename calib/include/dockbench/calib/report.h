// The calibration report: report.md (camera with 1-sigma, RMS beside
// OpenCV's, per-view table, dropped corners and views, cross-validation,
// projection uncertainty, images without the target), report.json with
// every figure, and PNG plots drawn by gnuplot: residual vectors over the
// image, per-view RMS bars, coverage of the image by corners, and the
// projection-uncertainty map.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dockbench/calib/calibrate.h"
#include "dockbench/calib/detect.h"
#include "dockbench/calib/target.h"
#include "dockbench/calib/uncertainty.h"

namespace dockbench::calib {

struct CalibrationReportInput {
  std::string title = "calib-air";
  std::string target_path, images_source;
  CalibrationTarget target;
  DetectionOptions detection;
  CalibrationOptions options;
  std::vector<ViewDetection> detections;  // every image or frame, in order
  std::vector<int>
      detection_of_view;  // calibration view i came from detections[detection_of_view[i]]
  CalibrationResult result;
  std::optional<CrossValidation> cross_validation;
  UncertaintyMap uncertainty;
};

std::string CalibrationReportJson(const CalibrationReportInput& in);
std::string CalibrationReportMarkdown(const CalibrationReportInput& in);

// Writes report.md, report.json and (when plots, and gnuplot is on the
// PATH) the PNGs into out_dir, atomically: all or nothing.
bool WriteCalibrationReport(const std::string& out_dir, const CalibrationReportInput& in,
                            bool plots, std::string* error);
// The same files into an existing folder, not atomically (for reports that
// nest this one in their own staging folder).
bool FillCalibrationReport(const std::string& dir, const CalibrationReportInput& in,
                           bool plots, std::string* error);

}  // namespace dockbench::calib

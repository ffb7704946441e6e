// Detection of a calibration target over the images or video frames of a
// command (calib-air, calib-water): progress, the detection cache, image
// sizes that must agree, and the errors when too few views have the target.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "dockbench/calib/calibrate.h"
#include "dockbench/calib/detect.h"
#include "dockbench/calib/report.h"
#include "dockbench/calib/target.h"
#include "dockbench/calib/view_set.h"
#include "dockbench/calib/water_calibration.h"
#include "dockbench/workflow/calib_request.h"
#include "outputs.h"

namespace dockbench {

struct DetectionSource {
  std::string images, video;  // one of them
  int frame_stride = 1;
  std::string cache_path;
  bool quiet = false;
  std::string command;  // names the progress line and notes
};

// The options calib-air and calib-water share: input, outputs, and the
// job's options (detection, the pinhole solver, the report), which are the
// table's (workflow/calib_request.h).
struct CalibFlags {
  std::string target_path, images, video, cache_path, report_dir, json_path;
  bool quiet = false, no_plots = false;
  int frame_stride = 1;
  workflow::CalibOptions options;
};
// The inputs and outputs these flags name (the cache is read and written).
void DeclareCalibOutputs(const CalibFlags& flags, CommandOutputs* outputs);
// `target_required`: calib-water's --predict needs no images. `own_model`:
// the command has a --model of its own (calib-water's water models), so the
// table's distortion model is not a flag.
void AddCalibFlags(CLI::App* cmd, std::shared_ptr<CalibFlags> flags, bool target_required,
                   bool own_model);
// The job's options checked once (workflow::CalibOptions::Validate);
// InputError naming the flag otherwise. workflow::DetectionOptionsOf and
// CalibrationOptionsOf then give the libraries' options.
void CheckCalibOptions(const CalibFlags& flags);
DetectionSource DetectionSourceOf(const CalibFlags& flags, const std::string& command);

// calib/view_set.h's detection with the command's progress line and cache
// note; throws InputError when it fails. Writes nothing: the updated cache
// comes back in ViewSet::cache_json.
calib::ViewSet DetectViews(const DetectionSource& source,
                           const calib::CalibrationTarget& target,
                           const calib::DetectionOptions& options,
                           CommandContext* context);

// The report options these flags give (calib/water_calibration.h).
calib::PinholeReportOptions PinholeReportOptionsOf(const CalibFlags& flags);
// The in-air tool's report of a pinhole calibration of these detections:
// cross-validation (--folds) and the uncertainty map included.
calib::CalibrationReportInput PinholeReportInput(const CalibFlags& flags,
                                                 const calib::CalibrationTarget& target,
                                                 const calib::DetectionOptions& detection,
                                                 const calib::CalibrationOptions& options,
                                                 const calib::ViewSet& detections,
                                                 const calib::CalibrationResult& result);

}  // namespace dockbench

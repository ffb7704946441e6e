#include "dockbench/workflow/calib_water_request.h"

#include <cmath>

namespace dockbench::workflow {

const char* WaterModelChoiceName(WaterModelChoice choice) {
  switch (choice) {
    case WaterModelChoice::kDefault:
      return "default";
    case WaterModelChoice::kPinhole:
      return "pinhole";
    case WaterModelChoice::kRefractive:
      return "refractive";
    case WaterModelChoice::kBoth:
      return "both";
  }
  return "?";
}

std::optional<WaterModelChoice> ParseWaterModelChoice(const std::string& name) {
  for (WaterModelChoice c : {WaterModelChoice::kPinhole, WaterModelChoice::kRefractive,
                             WaterModelChoice::kBoth})
    if (name == WaterModelChoiceName(c)) return c;
  return std::nullopt;
}

namespace {

bool RangesOf(const WaterFitOptions& fit, calib::WaterCalibrationOptions* options,
              std::string* error) {
  options->ranges_mm.clear();
  for (double r : fit.ranges_m) {
    if (!(r > 0.0) || !std::isfinite(r) || r > 1000.0) {
      *error = "--ranges: each in (0, 1000] m";
      return false;
    }
    options->ranges_mm.push_back(1000.0 * r);
  }
  return true;
}

// The refractive fit's options: a dome's when the port description is a
// dome, else a flat port's (its start from the description, or 20 mm).
bool RefractiveOptionsOf(const WaterFitOptions& fit,
                         const calib::WaterReportInput& inputs, double huber_px,
                         calib::WaterCalibrationOptions* options, std::string* error) {
  const bool dome = inputs.port_description && inputs.port_description->dome;
  if (dome && (fit.hold_distance || fit.hold_tilt)) {
    *error = "--hold-distance / --hold-tilt: flat-port options; " + inputs.port_path +
             " describes a dome";
    return false;
  }
  if (!dome && (fit.hold_offset || fit.radius_tolerance_mm != 0.0)) {
    *error =
        "--hold-offset / --radius-tolerance: dome-port options; give a dome description "
        "with --port";
    return false;
  }
  std::string why;
  if (dome) {
    calib::DomeRefractiveOptions& d = options->dome_options;
    d.initial_dome = *inputs.port_description->dome;
    d.estimate_offset = !fit.hold_offset;
    d.radius_tolerance_mm = fit.radius_tolerance_mm;
    d.estimate_water_index = fit.estimate_index;
    d.huber_px = huber_px;
    if (d.Validate(&why)) return true;
    *error = "--port / --radius-tolerance: " + why;
    return false;
  }
  calib::RefractiveOptions& f = options->flat_options;
  if (inputs.port_description)
    f.initial_port = *inputs.port_description->flat;
  else
    f.initial_port.distance_mm = 20.0;  // a start; the port file gives a better one
  f.estimate_distance = !fit.hold_distance;
  f.estimate_tilt = !fit.hold_tilt;
  f.estimate_water_index = fit.estimate_index;
  f.huber_px = huber_px;
  if (f.Validate(&why)) return true;
  *error = "--port: " + why;
  return false;
}

}  // namespace

bool WaterFitOptionsOf(const WaterFitOptions& fit, const calib::WaterReportInput& inputs,
                       const CalibOptions& calibration,
                       const std::vector<Eigen::Vector3d>& landmarks_mm,
                       calib::WaterCalibrationOptions* options, std::string* error) {
  const WaterModelChoice model =
      fit.model != WaterModelChoice::kDefault
          ? fit.model
          : (inputs.in_air ? WaterModelChoice::kBoth : WaterModelChoice::kPinhole);
  options->pinhole = model != WaterModelChoice::kRefractive;
  options->refractive = model != WaterModelChoice::kPinhole;
  if (fit.pinhole_output && !options->pinhole) {
    *error = "--pinhole-output: the pinhole model does not run with --model refractive";
    return false;
  }
  if (options->refractive && !inputs.in_air) {
    *error = std::string("--model ") + WaterModelChoiceName(model) +
             ": the refractive model needs the in-air calibration (--air)";
    return false;
  }
  if (!RangesOf(fit, options, error)) return false;
  if (!calibration.Validate(kTargetDetection | kCalibrationSolve, false, error))
    return false;
  options->landmarks_mm = landmarks_mm;
  options->folds = calibration.folds;
  options->pinhole_options = CalibrationOptionsOf(calibration);
  options->pinhole_report = PinholeReportOptionsOf(calibration);
  return RefractiveOptionsOf(fit, inputs, calibration.huber_px, options, error);
}

bool WaterPredictOptionsOf(const WaterFitOptions& fit,
                           const std::vector<Eigen::Vector3d>& landmarks_mm,
                           calib::WaterCalibrationOptions* options, std::string* error) {
  if (!RangesOf(fit, options, error)) return false;
  options->landmarks_mm = landmarks_mm;
  return true;
}

}  // namespace dockbench::workflow

// The choices of `dockbench calib-water` that are the job's, not the command
// line's: which models run, the refractive fit's options for a flat or a
// dome port, the range table; checked against what the inputs hold (an
// in-air calibration, a port description), so that the command only reads
// files, detects and stages.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "dockbench/calib/water_calibration.h"
#include "dockbench/calib/water_report.h"
#include "dockbench/workflow/calib_request.h"

namespace dockbench::workflow {

// Which models a calib-water run fits; kDefault: both with an in-air
// calibration, the pinhole alone without.
enum class WaterModelChoice { kDefault, kPinhole, kRefractive, kBoth };
// "default", "pinhole", "refractive", "both".
const char* WaterModelChoiceName(WaterModelChoice choice);
// nullopt for a name that is none of pinhole, refractive, both.
std::optional<WaterModelChoice> ParseWaterModelChoice(const std::string& name);

struct WaterFitOptions {
  WaterModelChoice model = WaterModelChoice::kDefault;
  bool estimate_index = false;                    // refractive: the water's index too
  bool hold_distance = false, hold_tilt = false;  // a flat port's, as given
  bool hold_offset = false;                       // a dome's camera offset, as given
  double radius_tolerance_mm = 0.0;               // a dome's radii: 0 held
  std::vector<double> ranges_m = {1, 2, 3, 5, 8, 12, 15};
  bool pinhole_output = false;  // the pinhole's camera file is asked for
};

// The options of calib/water_calibration.h for a fit on images: `inputs`
// holds what was read (in_air, port_description; their paths name them in
// errors), `calibration` the pinhole's options (the table's). false and
// *error naming the option when the choice cannot act: a dome's option with
// a flat port, the refractive model without --air, --pinhole-output without
// the pinhole model, a range out of (0, 1000] m.
bool WaterFitOptionsOf(const WaterFitOptions& fit, const calib::WaterReportInput& inputs,
                       const CalibOptions& calibration,
                       const std::vector<Eigen::Vector3d>& landmarks_mm,
                       calib::WaterCalibrationOptions* options, std::string* error);

// The same for --predict, which fits nothing: only the ranges and the
// layout act.
bool WaterPredictOptionsOf(const WaterFitOptions& fit,
                           const std::vector<Eigen::Vector3d>& landmarks_mm,
                           calib::WaterCalibrationOptions* options, std::string* error);

}  // namespace dockbench::workflow

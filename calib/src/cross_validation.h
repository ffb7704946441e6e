// The k-fold loop shared by the pinhole and the flat-port calibrations:
// view i is held out in fold i % folds, the model is fitted on the others,
// and each held-out view is posed with that model fixed (dockbench's pose
// pipeline) for its RMS.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "dockbench/calib/calibrate.h"

namespace dockbench::calib::internal {

struct FoldFit {
  bool ok = false;
  std::string message;
  CameraModel camera;
  double rms_px = 0.0;
  long points = 0;  // corners the fit used
};

CrossValidation CrossValidateViews(
    const std::vector<CalibrationView>& views, int folds,
    const std::function<FoldFit(const std::vector<CalibrationView>& train)>& fit);

}  // namespace dockbench::calib::internal

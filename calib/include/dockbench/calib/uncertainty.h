// Projection uncertainty across the image, as mrcal shows it: for the ray of
// each pixel of a grid, the 1-sigma of where the calibration would project
// it, from the parameter covariance of the calibration (the poses of the
// views marginalised). Worst direction: the square root of the larger
// eigenvalue of J P J^T, J = d pixel / d parameters at the fixed ray. Large
// values mark the parts of the image that the corners did not constrain
// (typically the corners of the frame, where only the distortion
// polynomial's extrapolation speaks).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dockbench/pose/camera.h"

namespace dockbench {

struct UncertaintyMap {
  bool ok = false;
  std::string message;
  double step_px = 0.0;
  int cols = 0, rows = 0;           // grid nodes at u = i step, v = j step
  std::vector<double> sigma_px;     // row-major; NaN where the pixel has no ray
  double min_px = 0.0, median_px = 0.0, max_px = 0.0;
  double centre_px = 0.0;           // at the principal point
  double At(int col, int row) const { return sigma_px[static_cast<std::size_t>(row) * cols + col]; }
};

// `covariance` is CalibrationResult::parameter_covariance: fx, fy, cx, cy and
// the model's distortion coefficients (radtan: 5, fisheye: 4).
UncertaintyMap ProjectionUncertaintyMap(const CameraModel& camera, const Eigen::MatrixXd& covariance,
                                        double step_px = 20.0);

}  // namespace dockbench

// Projection uncertainty across the image, computed as mrcal does: a point
// q seen at pixel p (at a given distance, or at infinity) is fixed in the
// world of the calibration targets, not in the camera. Perturbing the
// calibration (intrinsics and every view's pose, with their joint
// covariance) moves the camera relative to the targets as well; the
// perturbed camera frame is the mean over views of where each view's
// perturbed pose puts q, and q is projected through the perturbed
// intrinsics. The 1-sigma of that pixel, worst direction (square root of the
// larger eigenvalue of J C J^T), is the map. It is small where corners
// constrained the model and grows where none did (typically the corners of
// the frame, where only the distortion polynomial's extrapolation speaks).
// A shift of cx that a small camera rotation absorbs is not counted, which
// is why this is much smaller at the centre than the marginal sigma of cx.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dockbench/pose/camera.h"
#include "dockbench/pose/rigid3.h"

namespace dockbench::calib {

struct UncertaintyMap {
  bool ok = false;
  std::string message;
  double step_px = 0.0;
  double distance_mm = 0.0;      // 0: at infinity
  int cols = 0, rows = 0;        // grid nodes at u = i step, v = j step
  std::vector<double> sigma_px;  // row-major; NaN where the pixel has no ray
  double min_px = 0.0, median_px = 0.0, max_px = 0.0;
  double centre_px = 0.0;  // at the principal point
  double At(int col, int row) const {
    return sigma_px[static_cast<std::size_t>(row) * cols + col];
  }
};

// `covariance` is CalibrationResult::state_covariance: fx, fy, cx, cy, the
// model's distortion coefficients (radtan: 5, fisheye: 4), then per view of
// `cam_from_target` its angle-axis and translation (mm).
UncertaintyMap ProjectionUncertaintyMap(const CameraModel& camera,
                                        const std::vector<Rigid3d>& cam_from_target,
                                        const Eigen::MatrixXd& covariance,
                                        double distance_mm = 0.0, double step_px = 20.0);

}  // namespace dockbench::calib

// Statistics of the ground study: the paper's metric, per-trial
// distributions, and the boresight (compass-to-camera) misalignment.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace dockbench::groundtest {

using Vector6d = Eigen::Matrix<double, 6, 1>;  // yaw, pitch, roll (deg), x, y, z (mm)

// The paper's metric: per case the mean estimate over trials is compared with
// the ground truth, |mean - truth| per axis, then averaged over cases and the
// three orientation axes (deg) and the three position axes (mm).
struct PaperMetric {
  double orientation_deg = 0.0;
  double position_mm = 0.0;
};
PaperMetric ComputePaperMetric(const std::vector<Vector6d>& truths,
                               const std::vector<Vector6d>& mean_estimates);

// Difference of two angles in degrees, wrapped to (-180, 180].
double AngleDifferenceDeg(double a_deg, double b_deg);

struct Distribution {
  int count = 0;
  double mean = 0.0, median = 0.0, p95 = 0.0, max = 0.0;
};
// Order statistics by the nearest-rank method (p95 = value at rank ceil(0.95 n)).
Distribution Summarize(std::vector<double> values);

// A constant rotation B with R_estimate ~ B * R_truth for every case: the
// misalignment between the compass that gave the truth and the camera.
struct Boresight {
  bool valid = false;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d angle_axis_deg = Eigen::Vector3d::Zero();  // about camera x, y, z
  Eigen::Vector3d standard_error_deg = Eigen::Vector3d::Zero();
  double angle_deg = 0.0;
  int cases = 0;
};
Boresight EstimateBoresight(const std::vector<Eigen::Matrix3d>& R_truth,
                            const std::vector<Eigen::Matrix3d>& R_estimate);

}  // namespace dockbench::groundtest

#include "dockbench/groundtest/metrics.h"

#include <algorithm>
#include <cmath>

#include "dockbench/pose/rigid3.h"

namespace dockbench::groundtest {

double AngleDifferenceDeg(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d <= -180.0) d += 360.0;
  if (d > 180.0) d -= 360.0;
  return d;
}

PaperMetric ComputePaperMetric(const std::vector<Vector6d>& truths,
                               const std::vector<Vector6d>& means) {
  PaperMetric m;
  const std::size_t n = std::min(truths.size(), means.size());
  if (n == 0) return m;
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a)
      m.orientation_deg += std::abs(AngleDifferenceDeg(means[i][a], truths[i][a]));
    for (int a = 3; a < 6; ++a) m.position_mm += std::abs(means[i][a] - truths[i][a]);
  }
  m.orientation_deg /= 3.0 * n;
  m.position_mm /= 3.0 * n;
  return m;
}

Distribution Summarize(std::vector<double> v) {
  Distribution d;
  d.count = static_cast<int>(v.size());
  if (v.empty()) {
    d.mean = d.median = d.p95 = d.max = std::nan("");
    return d;
  }
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  d.mean = sum / v.size();
  auto rank = [&](double q) {
    const std::size_t k = static_cast<std::size_t>(std::ceil(q * v.size()));
    return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
  };
  d.median = rank(0.5);
  d.p95 = rank(0.95);
  d.max = v.back();
  return d;
}

Boresight EstimateBoresight(const std::vector<Eigen::Matrix3d>& R_truth,
                            const std::vector<Eigen::Matrix3d>& R_estimate) {
  Boresight b;
  const std::size_t n = std::min(R_truth.size(), R_estimate.size());
  b.cases = static_cast<int>(n);
  if (n < 2) return b;
  // Chordal L2 mean of the per-case misalignments.
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) sum += R_estimate[i] * R_truth[i].transpose();
  b.rotation = NearestRotation(sum);
  const Eigen::Vector3d aa = AngleAxisFromRotation(b.rotation);
  b.angle_axis_deg = aa * 180.0 / M_PI;
  b.angle_deg = aa.norm() * 180.0 / M_PI;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d r =
        AngleAxisFromRotation(b.rotation.transpose() * R_estimate[i] *
                              R_truth[i].transpose()) *
        180.0 / M_PI;
    mean += r;
    sq += r.cwiseProduct(r);
  }
  mean /= n;
  const Eigen::Vector3d var =
      (sq / n - mean.cwiseProduct(mean)).cwiseMax(0.0) * n / (n - 1.0);
  b.standard_error_deg = (var / n).cwiseSqrt();
  b.valid = b.rotation.allFinite();
  return b;
}

}  // namespace dockbench::groundtest

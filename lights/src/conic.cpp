#include "conic.h"

#include <Eigen/LU>
#include <cmath>

namespace dockbench::lights::internal {

bool Conic::IsEllipse() const {
  return coeffs[1] * coeffs[1] - 4.0 * coeffs[0] * coeffs[2] < 0.0;
}

double Conic::SampsonDistance(const Eigen::Vector2d& p) const {
  const double x = p.x(), y = p.y();
  const auto& k = coeffs;
  const double value =
      k[0] * x * x + k[1] * x * y + k[2] * y * y + k[3] * x + k[4] * y + k[5];
  const double gx = 2.0 * k[0] * x + k[1] * y + k[3];
  const double gy = k[1] * x + 2.0 * k[2] * y + k[4];
  const double g = std::hypot(gx, gy);
  return g > 0.0 ? std::abs(value) / g : std::abs(value) * 1e12;
}

std::optional<Conic> ConicThrough(const Eigen::Vector2d* const points[5]) {
  // Centre and scale the points so the 5x6 system is well conditioned, solve
  // for its null vector, and map the conic back.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int i = 0; i < 5; ++i) mean += *points[i];
  mean /= 5.0;
  double scale = 0.0;
  for (int i = 0; i < 5; ++i) scale += (*points[i] - mean).norm();
  scale /= 5.0;
  if (!(scale > 0.0)) return std::nullopt;
  Eigen::Matrix<double, 5, 6> A;
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector2d q = (*points[i] - mean) / scale;
    A.row(i) << q.x() * q.x(), q.x() * q.y(), q.y() * q.y(), q.x(), q.y(), 1.0;
  }
  // The null vector by LU (an SVD costs 5x more, and the matcher fits
  // thousands of these per frame when spurious blobs abound).
  Eigen::FullPivLU<Eigen::Matrix<double, 5, 6>> lu(A);
  lu.setThreshold(1e-9);
  if (lu.rank() < 5) return std::nullopt;  // degenerate five points
  const Eigen::Matrix<double, 6, 1> n = lu.kernel().col(0).normalized();
  // Substitute q = (p - m) / s: expand each term in p.
  const double a = n[0] / (scale * scale), b = n[1] / (scale * scale),
               c = n[2] / (scale * scale);
  const double d = n[3] / scale, e = n[4] / scale, f = n[5];
  const double mx = mean.x(), my = mean.y();
  Conic conic;
  conic.coeffs << a, b, c, d - 2.0 * a * mx - b * my, e - 2.0 * c * my - b * mx,
      f + a * mx * mx + b * mx * my + c * my * my - d * mx - e * my;
  return conic;
}

}  // namespace dockbench::lights::internal

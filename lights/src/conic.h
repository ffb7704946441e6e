// Conics through image points (internal to the matcher).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace dockbench::lights::internal {

// a x^2 + b x y + c y^2 + d x + e y + f = 0 in the coordinates it was fitted in.
struct Conic {
  Eigen::Matrix<double, 6, 1> coeffs;
  bool IsEllipse() const;
  // First-order (Sampson) distance of a point to the conic, same units as the points.
  double SampsonDistance(const Eigen::Vector2d& p) const;
};

// The conic through five points; nullopt when four are (nearly) collinear.
std::optional<Conic> ConicThrough(const Eigen::Vector2d* const points[5]);

}  // namespace dockbench::lights::internal

#include "design_placement.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace dockbench::layout::internal {

double PlacementViolationMm(const DesignSpec& spec, const Eigen::Vector3d& p_mm) {
  const Eigen::Vector2d xy = p_mm.head<2>();
  const double r = xy.norm();
  double v =
      std::max(0.0, spec.min_radius_mm - r) + std::max(0.0, r - spec.max_radius_mm);
  for (const auto& z : spec.keep_out)
    v += std::max(0.0, z.radius_mm - (xy - z.centre_mm).norm());
  return v;
}

double LayoutPlacementViolationMm(const DesignSpec& spec, const Layout& layout) {
  double v = 0.0;
  const auto& L = layout.landmarks;
  for (std::size_t i = 0; i < L.size(); ++i) {
    const Eigen::Vector3d& p = L[i].position_in_station_mm;
    v += PlacementViolationMm(spec, p);
    v += std::max(0.0, -spec.max_height_mm - p.z()) + std::max(0.0, p.z());
    for (std::size_t j = i + 1; j < L.size(); ++j)
      v += std::max(0.0, spec.min_spacing_mm - (p - L[j].position_in_station_mm).norm());
  }
  return v;
}

PlacementSampler::PlacementSampler(const DesignSpec& spec) : spec_(spec) {
  // Angles every 0.1 deg; radii every quarter spacing, at most 50 rings.
  const double span = spec.max_radius_mm - spec.min_radius_mm;
  const int rings =
      span > 0.0
          ? std::clamp(static_cast<int>(std::ceil(span / (0.25 * spec.min_spacing_mm))),
                       1, 50) +
                1
          : 1;
  const int angles = rings > 1 ? 720 : 3600;
  for (int k = 0; k < rings; ++k) {
    const double r =
        rings > 1 ? spec.min_radius_mm + span * k / (rings - 1) : spec.min_radius_mm;
    for (int a = 0; a < angles; ++a) {
      const double t = 2.0 * M_PI * a / angles;
      const Eigen::Vector3d p(r * std::cos(t), r * std::sin(t), 0.0);
      if (PlacementViolationMm(spec, p) == 0.0) allowed_.push_back(p.head<2>());
    }
  }
}

int PlacementSampler::Throw(int n, std::mt19937_64* rng,
                            std::vector<Eigen::Vector3d>* out) const {
  out->clear();
  std::vector<int> order(allowed_.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), *rng);
  std::uniform_real_distribution<double> height(0.0, spec_.max_height_mm);
  for (int i : order) {
    if (static_cast<int>(out->size()) == n) break;
    const Eigen::Vector3d p(allowed_[i].x(), allowed_[i].y(),
                            spec_.max_height_mm > 0.0 ? -height(*rng) : 0.0);
    bool spaced = true;
    for (const auto& q : *out) spaced = spaced && (p - q).norm() >= spec_.min_spacing_mm;
    if (spaced) out->push_back(p);
  }
  return static_cast<int>(out->size());
}

bool PlacementSampler::Place(int n, std::mt19937_64* rng,
                             std::vector<Eigen::Vector3d>* out) const {
  for (int attempt = 0; attempt < 20; ++attempt)
    if (Throw(n, rng, out) == n) return true;
  return false;
}

int PlacementSampler::MostPlaced(int n, std::mt19937_64* rng) const {
  int most = 0;
  std::vector<Eigen::Vector3d> out;
  for (int attempt = 0; attempt < 20 && most < n; ++attempt)
    most = std::max(most, Throw(n, rng, &out));
  return most;
}

}  // namespace dockbench::layout::internal

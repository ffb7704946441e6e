#include "blurred_disc.h"

#include <algorithm>
#include <cmath>

namespace dockbench::render::internal {
namespace {

// How many PSF sigmas the blur reaches (the Gaussian's tail beyond is
// below 1e-14 of its peak).
constexpr double kReachSigmas = 8.0;
constexpr int kTableStepsPerSigma = 16;
constexpr int kSimpsonIntervals = 48;

// The disc's blurred value at distance rho: the mass inside the disc of a
// 2-D Gaussian centred rho from its centre. Across the disc at x = r cos t
// its chord holds erf(r sin t / (s sqrt 2)) of the Gaussian's other axis,
// so the mass is the integral over t in [0, pi] of that, the Gaussian's
// density at x - rho and r sin t; by Simpson's rule over the t where the
// density is not negligible (smooth in t, where it is not in x at the
// disc's edge).
double Profile(double radius, double sigma, double rho) {
  const double reach = kReachSigmas * sigma;
  const double t0 = std::acos(std::clamp((rho + reach) / radius, -1.0, 1.0));
  const double t1 = std::acos(std::clamp((rho - reach) / radius, -1.0, 1.0));
  if (!(t1 > t0)) return 0.0;
  const double density = 1.0 / (std::sqrt(2.0 * M_PI) * sigma);
  auto integrand = [&](double t) {
    const double d = (radius * std::cos(t) - rho) / sigma, h = radius * std::sin(t);
    return std::exp(-0.5 * d * d) * std::erf(h / (M_SQRT2 * sigma)) * h;
  };
  const double step = (t1 - t0) / kSimpsonIntervals;
  double sum = integrand(t0) + integrand(t1);
  for (int i = 1; i < kSimpsonIntervals; ++i)
    sum += (i % 2 ? 4.0 : 2.0) * integrand(t0 + i * step);
  return std::clamp(sum * step / 3.0 * density, 0.0, 1.0);
}

}  // namespace

BlurredDisc::BlurredDisc(double radius_px, double psf_sigma_px) {
  const double reach = kReachSigmas * psf_sigma_px;
  inner_ = std::max(0.0, radius_px - reach);
  outer_ = radius_px + reach;
  step_ = psf_sigma_px / kTableStepsPerSigma;
  const int n = static_cast<int>(std::ceil((outer_ - inner_) / step_)) + 2;
  table_.resize(n);
  for (int i = 0; i < n; ++i)
    table_[i] = Profile(radius_px, psf_sigma_px, inner_ + i * step_);
}

double BlurredDisc::At(double distance_px) const {
  if (inner_ > 0.0 && distance_px <= inner_) return 1.0;
  if (distance_px >= outer_) return 0.0;
  const double x = (distance_px - inner_) / step_;
  const int i = std::min(static_cast<int>(x), static_cast<int>(table_.size()) - 2);
  const double f = x - i;
  return table_[i] + f * (table_[i + 1] - table_[i]);
}

void AddBlurredDisc(const Eigen::Vector2d& centre, const BlurredDisc& disc,
                    const Eigen::Vector3d& surface_bgr, int supersample, cv::Mat* layer) {
  const double reach = disc.outer_px() + 1.0;
  const int c0 = std::max(0, static_cast<int>(std::floor(centre.x() - reach)));
  const int c1 =
      std::min(layer->cols - 1, static_cast<int>(std::ceil(centre.x() + reach)));
  const int r0 = std::max(0, static_cast<int>(std::floor(centre.y() - reach)));
  const int r1 =
      std::min(layer->rows - 1, static_cast<int>(std::ceil(centre.y() + reach)));
  const double step = 1.0 / supersample;
  // A pixel's nearest and farthest points from the centre bound where the
  // profile is read: all inside inner_px, 1; all beyond outer_px, 0.
  const double half_diagonal = std::sqrt(0.5);
  for (int row = r0; row <= r1; ++row) {
    auto* px = layer->ptr<cv::Vec3f>(row);
    for (int col = c0; col <= c1; ++col) {
      const double dx = col - centre.x(), dy = row - centre.y();
      const double d = std::hypot(dx, dy);
      double value = 0.0;
      if (d + half_diagonal <= disc.inner_px() && disc.inner_px() > 0.0) {
        value = 1.0;
      } else if (d - half_diagonal < disc.outer_px()) {
        for (int i = 0; i < supersample; ++i)
          for (int j = 0; j < supersample; ++j)
            value += disc.At(
                std::hypot(dx - 0.5 + (j + 0.5) * step, dy - 0.5 + (i + 0.5) * step));
        value /= supersample * supersample;
      }
      if (value <= 0.0) continue;
      for (int ch = 0; ch < 3; ++ch)
        px[col][ch] += static_cast<float>(value * surface_bgr[ch]);
    }
  }
}

}  // namespace dockbench::render::internal

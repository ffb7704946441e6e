// A Gaussian window's centroid iteration (SExtractor's windowed positions),
// private to the detector: the core centre's flanks (core_centre.h) and a
// small unkeyed light's centre (windowed_centroid.h) settle it alike.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace dockbench::lights::internal {

// A window of sigma about centre: its rows and columns within 3 sigma and a
// pixel (inside rows x cols) and its separable factors over them.
struct GaussianWindow {
  int r0 = 0, r1 = -1, c0 = 0, c1 = -1;
  std::vector<double> along_u, along_v;
  GaussianWindow(int rows, int cols, const Eigen::Vector2d& centre, double sigma) {
    const double reach = 3.0 * sigma + 1.0, inverse_2s2 = 0.5 / (sigma * sigma);
    r0 = std::max(0, static_cast<int>(std::floor(centre.y() - reach)));
    r1 = std::min(rows - 1, static_cast<int>(std::ceil(centre.y() + reach)));
    c0 = std::max(0, static_cast<int>(std::floor(centre.x() - reach)));
    c1 = std::min(cols - 1, static_cast<int>(std::ceil(centre.x() + reach)));
    for (int c = c0; c <= c1; ++c)
      along_u.push_back(std::exp(-(c - centre.x()) * (c - centre.x()) * inverse_2s2));
    for (int r = r0; r <= r1; ++r)
      along_v.push_back(std::exp(-(r - centre.y()) * (r - centre.y()) * inverse_2s2));
  }
  double At(int r, int c) const { return along_v[r - r0] * along_u[c - c0]; }
};

struct SettledWindow {
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  bool flux = true;  // false: a window held no flux (centre_px is its last)
};

// The window moves by twice its weighted mean offset (the fixed point of a
// Gaussian light's windowed centroid in one step) until a step is under
// 1e-3 px, at most 12 times. weight(r, c): a pixel's weight before the
// window, 0 for one not weighed.
template <typename Weight>
SettledWindow SettleWindow(int rows, int cols, double sigma, Eigen::Vector2d centre,
                           const Weight& weight) {
  for (int iteration = 0; iteration < 12; ++iteration) {
    const GaussianWindow g(rows, cols, centre, sigma);
    double w_sum = 0.0, wu = 0.0, wv = 0.0;
    for (int r = g.r0; r <= g.r1; ++r)
      for (int c = g.c0; c <= g.c1; ++c) {
        const double w = g.At(r, c) * weight(r, c);
        w_sum += w;
        wu += w * (c - centre.x());
        wv += w * (r - centre.y());
      }
    if (!(w_sum > 0.0)) return {centre, false};
    const Eigen::Vector2d step(2.0 * wu / w_sum, 2.0 * wv / w_sum);
    centre += step;
    if (step.norm() < 1e-3) break;
  }
  return {centre, true};
}

}  // namespace dockbench::lights::internal

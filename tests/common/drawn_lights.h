// Blue LEDs drawn into a BGR image, as the pool footage shows them: a
// saturated blue halo, a white core where every channel saturates (the
// colour key's cases; the renderer's lights have no white core).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>

namespace dockbench::test_fixtures {

// A blue LED as the pool footage shows one (docs/lights.md): a saturated
// white core inside a saturated blue halo whose green and red fall off
// faster. A Gaussian of width halo_px added to the image.
inline void DrawBlueLed(cv::Mat* image, const Eigen::Vector2d& centre_px,
                        double halo_px) {
  // Beyond 5 widths the light adds less than 0.002 of a level: nothing.
  const int reach = static_cast<int>(std::ceil(5.0 * halo_px));
  const int c0 = std::max(0, static_cast<int>(centre_px.x()) - reach);
  const int c1 = std::min(image->cols - 1, static_cast<int>(centre_px.x()) + reach);
  const int r0 = std::max(0, static_cast<int>(centre_px.y()) - reach);
  const int r1 = std::min(image->rows - 1, static_cast<int>(centre_px.y()) + reach);
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) {
      const double d2 = (Eigen::Vector2d(c, r) - centre_px).squaredNorm();
      const double t = std::exp(-d2 / (2.0 * halo_px * halo_px));
      auto& p = image->at<cv::Vec3b>(r, c);
      const double add[3] = {400.0 * t, 300.0 * std::pow(t, 1.5),
                             250.0 * std::pow(t, 3.0)};
      for (int ch = 0; ch < 3; ++ch)
        p[ch] = cv::saturate_cast<std::uint8_t>(std::max<double>(p[ch], p[ch] + add[ch]));
    }
}

// What the pool footage does to a light on the funnel's rim: the halo's side
// towards the rim washed out (too white for the key, not white enough for
// a core), and the light's rows combed by interlacing (the even and odd rows
// shifted apart sideways by `comb` px each way, some rows dimmer).
inline void WashOutAndComb(cv::Mat* image, const Eigen::Vector2d& centre,
                           double radius_px, int comb) {
  const cv::Rect box(static_cast<int>(centre.x() - radius_px) - comb,
                     static_cast<int>(centre.y() - radius_px),
                     static_cast<int>(2 * radius_px) + 2 * comb + 1,
                     static_cast<int>(2 * radius_px) + 1);
  cv::Mat light = (*image)(box).clone();
  for (int r = 0; r < light.rows; ++r)
    for (int c = 0; c < light.cols; ++c) {
      auto& p = light.at<cv::Vec3b>(r, c);
      const bool core = p[0] >= 230 && p[1] >= 230 && p[2] >= 230;
      const bool upper = box.y + r < centre.y() + 0.3 * radius_px;
      if (upper && !core && p[0] >= 200) p = cv::Vec3b(255, 210, 210);
    }
  for (int r = 0; r < light.rows; ++r) {
    const bool even = (box.y + r) % 2 == 0;
    const int shift = even ? comb : -comb;
    for (int c = 0; c < light.cols; ++c) {
      const int from = c - shift;
      cv::Vec3b p = from >= 0 && from < light.cols ? light.at<cv::Vec3b>(r, from)
                                                   : light.at<cv::Vec3b>(r, c);
      // Every third row a little dimmer, as motion leaves some rows of a
      // combed core (frame 6415): those drop below the core's level, and
      // the core falls apart into bands of rows.
      if ((box.y + r) % 3 == 0)
        p = cv::Vec3b(p[0], static_cast<std::uint8_t>(p[1] * 0.88),
                      static_cast<std::uint8_t>(p[2] * 0.88));
      image->at<cv::Vec3b>(box.y + r, box.x + c) = p;
    }
  }
}

}  // namespace dockbench::test_fixtures

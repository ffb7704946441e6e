#include "windowed_centroid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "background_map.h"
#include "gaussian_window.h"

namespace dockbench::lights::internal {
namespace {

// How far the window may settle from its start before it reaches the
// crop's edge, and the narrowest window worth settling (the caller's
// narrowest is 0.7 px).
constexpr double kSettleSlackPx = 0.25;
constexpr double kNarrowestWindowPx = 0.5;

// A pixel's noise: its read noise, the pixel noise less the shot noise of
// the level it was measured on (its mean over the frame), and its own shot
// noise. The water by a light is not that level: the coastal renders'
// lights at 10 m sit on water 1.4-1.6 times the frame's mean, 1.13 times
// its variance (docs/lights.md, "The water's own shot noise"). The planes'
// sum has each plane's noise at its weight's square. A clipped pixel is
// counted at full scale, not as noiseless: at a saturated core's edge
// pixels flip in and out of the clip with the noise. A frame without two
// neighbouring unclipped pixels has no pixel noise: its spread then, at its
// median. The read noise is never below zero: a shot noise the frame's
// noise cannot hold is then all the noise there is.
class PixelVariance {
 public:
  PixelVariance(const PhotometryContext& x, bool exact) : x_(x) {
    auto read = [&](double noise, double level) {
      return std::max(0.0, noise * noise - ShotVariance(x, level));
    };
    if (!exact) {
      planes_ = 1;
      weight2_[0] = 1.0;
      read_[0] = x.pixel_noise > 0.0 ? read(x.pixel_noise, x.pixel_noise_level)
                                     : read(x.sigma_n, x.background_median);
      return;
    }
    for (int ch = 0; ch < 3; ++ch) {
      weight2_[ch] = x.plane_weights_bgr[ch] * x.plane_weights_bgr[ch];
      read_[ch] = read(x.plane_noise_bgr[ch], x.plane_noise_level_bgr[ch]);
    }
  }
  // values: the channel's pixel, or each plane's.
  double operator()(const double* values) const {
    double variance = 0.0;
    for (int ch = 0; ch < planes_; ++ch)
      variance += weight2_[ch] * (read_[ch] + ShotVariance(x_, values[ch]));
    return variance;
  }

 private:
  const PhotometryContext& x_;
  int planes_ = 3;
  double weight2_[3] = {0.0, 0.0, 0.0}, read_[3] = {0.0, 0.0, 0.0};
};

template <typename Pixel>
WindowedCentroidResult Windowed(const BandCrop& crop, int k, double background,
                                double sigma, const Eigen::Vector2d& start,
                                const PhotometryContext& x) {
  const cv::Mat& channel = crop.channel;
  const cv::Mat& labels = *crop.labels;
  const cv::Point origin = crop.rect.tl();
  WindowedCentroidResult out;
  auto own = [&](int label) { return label == 0 || label == k; };
  // The ring's level holds at start; the map says how the water rises or
  // falls from there (on the coastal renders' slope a level window put the
  // lights 0.01-0.03 px up the slope, the range 15-32 ppm long).
  const BackgroundMap* map = x.background_map;
  const double at_start = map ? map->At(start.x() + origin.x, start.y() + origin.y) : 0.0;
  auto level = [&](int r, int c) {
    return map ? background + map->At(c + origin.x, r + origin.y) - at_start : background;
  };
  // The window must lie inside the crop (the band's rows and a margin, cut
  // by the frame): a window the crop's edge cuts is not symmetric about its
  // centre, and what the level leaves over (a halo's ring, the light's own
  // wings) then pulls it from the cut side.
  auto room = [&](const Eigen::Vector2d& p) {
    return std::min(
        {p.x(), p.y(), channel.cols - 1.0 - p.x(), channel.rows - 1.0 - p.y()});
  };
  sigma = std::min(sigma, (room(start) - 1.0 - kSettleSlackPx) / 3.0);
  if (!(sigma >= kNarrowestWindowPx)) return out;
  // A colour frame's weighted channel is rounded twice to the planes' depth
  // (two addWeighted passes), which adds 0.14-0.26 count^2 to an 8-bit
  // pixel's noise, more where the planes' levels make the roundings
  // disagree (docs/lights.md, "The channel's rounding"): the window weighs
  // the planes' weighted sum itself.
  const bool exact = !crop.planes.empty() && x.plane_noise_bgr.maxCoeff() > 0.0;
  const Eigen::Vector3d& wp = x.plane_weights_bgr;
  // Each pixel's value over its level once, over all the window can reach
  // (it settles within sigma of start): NaN where another blob is.
  const double reach = 4.0 * sigma + 2.0;
  const cv::Rect patch =
      cv::Rect(cv::Point(static_cast<int>(std::floor(start.x() - reach)),
                         static_cast<int>(std::floor(start.y() - reach))),
               cv::Point(static_cast<int>(std::ceil(start.x() + reach)) + 1,
                         static_cast<int>(std::ceil(start.y() + reach)) + 1)) &
      cv::Rect(0, 0, channel.cols, channel.rows);
  cv::Mat above(patch.size(), CV_64F);
  for (int r = 0; r < patch.height; ++r) {
    const int rr = r + patch.y;
    const int* label = labels.ptr<int>(rr);
    const Pixel* value = channel.ptr<Pixel>(rr);
    const Pixel* b = exact ? crop.planes[0].ptr<Pixel>(rr) : nullptr;
    const Pixel* gr = exact ? crop.planes[1].ptr<Pixel>(rr) : nullptr;
    const Pixel* rd = exact ? crop.planes[2].ptr<Pixel>(rr) : nullptr;
    double* out_row = above.ptr<double>(r);
    for (int c = 0; c < patch.width; ++c) {
      const int cc = c + patch.x;
      const double v =
          exact ? wp[0] * b[cc] + wp[1] * gr[cc] + wp[2] * rd[cc] : value[cc];
      out_row[c] =
          own(label[cc]) ? v - level(rr, cc) : std::numeric_limits<double>::quiet_NaN();
    }
  }
  const Eigen::Vector2d corner(patch.x, patch.y);
  const SettledWindow settled =
      SettleWindow(patch.height, patch.width, sigma, start - corner, [&](int r, int c) {
        const double a = above.ptr<double>(r)[c];
        return std::isnan(a) ? 0.0 : a;
      });
  if (!settled.flux) return out;
  const Eigen::Vector2d centre = settled.centre_px + corner;
  if (!((centre - start).norm() <= sigma)) return out;
  if (!(room(centre) >= 3.0 * sigma + 1.0)) return out;
  // At the fixed point F(c) = sum g w (x - c) = 0 a pixel's noise dI moves
  // the centre by g (x - c) dI / sum g w (1 - (x - c)^2 / sigma^2) per axis.
  const GaussianWindow g(patch.height, patch.width, centre - corner, sigma);
  const double inverse_s2 = 1.0 / (sigma * sigma);
  // Each pixel's noise at the settled window only: the channel's pixel, or
  // each plane's.
  const PixelVariance pixel_variance(x, exact);
  auto variance_at = [&](int r, int c) {
    const int rr = r + patch.y, cc = c + patch.x;
    const double values[3] = {
        exact ? static_cast<double>(crop.planes[0].ptr<Pixel>(rr)[cc])
              : static_cast<double>(channel.ptr<Pixel>(rr)[cc]),
        exact ? static_cast<double>(crop.planes[1].ptr<Pixel>(rr)[cc]) : 0.0,
        exact ? static_cast<double>(crop.planes[2].ptr<Pixel>(rr)[cc]) : 0.0};
    return pixel_variance(values);
  };
  double noise_u = 0.0, noise_v = 0.0, slope_u = 0.0, slope_v = 0.0;
  for (int r = g.r0; r <= g.r1; ++r) {
    const double* row = above.ptr<double>(r);
    const double gv = g.along_v[r - g.r0], dv = r + corner.y() - centre.y();
    for (int c = g.c0; c <= g.c1; ++c) {
      if (std::isnan(row[c])) continue;
      const double window = gv * g.along_u[c - g.c0], du = c + corner.x() - centre.x();
      const double w = window * row[c];
      const double var = variance_at(r, c);
      noise_u += window * window * du * du * var;
      noise_v += window * window * dv * dv * var;
      slope_u += w * (1.0 - du * du * inverse_s2);
      slope_v += w * (1.0 - dv * dv * inverse_s2);
    }
  }
  if (!(slope_u > 0.0 && slope_v > 0.0)) return out;
  // No pixel grid's term (CentroidSigma's): the window's sum has no edge
  // for the light's place on the grid to move (its bias on the renders a
  // third to a seventh of the thresholded centroid's, docs/lights.md).
  const double var_u = noise_u / (slope_u * slope_u),
               var_v = noise_v / (slope_v * slope_v);
  out.sigma_px = std::max(x.centroid_sigma_floor_px, std::sqrt(0.5 * (var_u + var_v)));
  // A noiseless frame states no sigma to weigh by: the thresholded
  // centroid's, with its grid term, stays.
  if (!(out.sigma_px > 0.0 && std::isfinite(out.sigma_px))) return out;
  out.centre_px = centre;
  out.ok = true;
  return out;
}

}  // namespace

WindowedCentroidResult WindowedCentroid(const BandCrop& crop, int k, double background,
                                        double window_sigma_px,
                                        const Eigen::Vector2d& start,
                                        const PhotometryContext& x) {
  return crop.channel.depth() == CV_8U
             ? Windowed<std::uint8_t>(crop, k, background, window_sigma_px, start, x)
             : Windowed<std::uint16_t>(crop, k, background, window_sigma_px, start, x);
}

}  // namespace dockbench::lights::internal

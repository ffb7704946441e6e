#include "windowed_centroid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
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
// sum has each plane's noise at its weight's square; the excess, a
// difference of two channels, each channel's at its own value. A clipped
// plane is noiseless: the clear-water renders' pure-colour lights, clipped
// in their colour, scattered 0.81 (4.5 m) and 0.94 (7 m) times what
// counting their clipped pixels at full scale stated (the pixels that flip
// in and out of the clip are the unclipped ones beside it, counted in
// full). A frame without two neighbouring unclipped pixels has no pixel
// noise: its spread then, at its median. The read noise is never below
// zero: a shot noise the frame's noise cannot hold is then all the noise
// there is.
class PixelVariance {
 public:
  enum class Source { kChannel, kPlanes, kExcess };
  PixelVariance(const PhotometryContext& x, Source source) : x_(x), source_(source) {
    auto read = [&](double noise, double level) { return ReadVariance(x, noise, level); };
    switch (source) {
      case Source::kChannel:
        read_[0] = x.pixel_noise > 0.0 ? read(x.pixel_noise, x.pixel_noise_level)
                                       : read(x.sigma_n, x.background_median);
        return;
      case Source::kPlanes:
        for (int ch = 0; ch < 3; ++ch) {
          weight2_[ch] = x.plane_weights_bgr[ch] * x.plane_weights_bgr[ch];
          read_[ch] = read(x.plane_noise_bgr[ch], x.plane_noise_level_bgr[ch]);
        }
        return;
      case Source::kExcess:
        // Without the two channels' noise, the frame's spread in each.
        read_[0] = x.excess_noise > 0.0 ? x.weakest_read_noise * x.weakest_read_noise
                                        : x.sigma_n * x.sigma_n;
        read_[1] = x.excess_noise > 0.0 ? x.light_read_noise * x.light_read_noise
                                        : x.sigma_n * x.sigma_n;
        return;
    }
  }
  // values: the channel's pixel; each plane's; or the weakest channel's and
  // the excess over it.
  double operator()(const double* values) const {
    auto plane = [&](double read, double value) {
      return value >= x_.full_scale ? 0.0 : read + ShotVariance(x_, value);
    };
    if (source_ == Source::kChannel) return plane(read_[0], values[0]);
    if (source_ == Source::kExcess)
      return plane(read_[0], values[0]) + plane(read_[1], values[0] + values[1]);
    double variance = 0.0;
    for (int ch = 0; ch < 3; ++ch)
      variance += weight2_[ch] * plane(read_[ch], values[ch]);
    return variance;
  }

 private:
  const PhotometryContext& x_;
  Source source_;
  double weight2_[3] = {0.0, 0.0, 0.0}, read_[3] = {0.0, 0.0, 0.0};
};

// A clipped light's radial profile (ClipGridVariance): its unclipped
// pixels' mean level in bins of 0.1 px of distance, extended inward along
// its innermost slope to at least the clip, clipped, as a table 1/50 px
// apart. Distances beyond kMaxDistancePx are left out (a bound on the
// tables whatever the metric).
class ClippedProfile {
 public:
  // samples: (distance, level) of the unclipped pixels.
  ClippedProfile(const std::vector<std::pair<double, double>>& samples, double clip) {
    std::vector<double> bin_d, bin_v, bin_n;
    for (const auto& [d, v] : samples) {
      if (!(d <= kMaxDistancePx)) continue;
      const size_t bin = static_cast<size_t>(d / kBinPx);
      if (bin >= bin_n.size())
        bin_d.resize(bin + 1), bin_v.resize(bin + 1), bin_n.resize(bin + 1);
      bin_d[bin] += d;
      bin_v[bin] += v;
      bin_n[bin] += 1.0;
    }
    std::vector<double> at_d, at_v;
    for (size_t i = 0; i < bin_n.size(); ++i)
      if (bin_n[i] > 0.0) {
        at_d.push_back(bin_d[i] / bin_n[i]);
        at_v.push_back(bin_v[i] / bin_n[i]);
      }
    if (at_d.size() < 2) return;
    // The clipped pixels lie inside.
    const double slope = (at_v[1] - at_v[0]) / (at_d[1] - at_d[0]);
    at_v.insert(at_v.begin(), std::max(clip, at_v[0] - slope * at_d[0]));
    at_d.insert(at_d.begin(), 0.0);
    for (size_t i = 1; i < at_d.size(); ++i)
      while (table_.size() * kTablePx < at_d[i]) {
        const double t =
            (table_.size() * kTablePx - at_d[i - 1]) / (at_d[i] - at_d[i - 1]);
        table_.push_back(std::min(clip, at_v[i - 1] + t * (at_v[i] - at_v[i - 1])));
      }
    table_.push_back(std::min(clip, at_v.back()));
    // Where the light has faded into the water (under a hundredth of the
    // clip, for good) the model is the water's, none: the places' sums stop
    // there.
    size_t last = table_.size();
    while (last > 1 && std::abs(table_[last - 1]) < 0.01 * clip) --last;
    table_.resize(last);
    table_.push_back(0.0);
  }
  bool ok() const { return table_.size() > 1; }
  double At(double d) const {
    return table_[std::min(table_.size() - 1, static_cast<size_t>(d / kTablePx + 0.5))];
  }
  // The distance beyond which At is 0.
  double reach_px() const { return (table_.size() - 1) * kTablePx; }

 private:
  static constexpr double kBinPx = 0.1, kTablePx = 0.02, kMaxDistancePx = 200.0;
  std::vector<double> table_;
};

// The pixel grid's error of a clipped light. Where the light's planes clip,
// its profile has a knee, and a window's sum over the pixels aliases it as
// the disc's edge did in the renderer (docs/lights.md, "A clipped core's
// grid"): a blurred disc 1.5-4 px in radius, clipped anywhere from its
// peak to a fifth of it, is centred 0.002-0.03 px RMS off over where it
// falls on the grid, unclipped 0.0001-0.0003. That error is the light's own
// profile's: its unclipped pixels' mean level in bins of 0.1 px of
// distance from the centre (in the metric of the window's second moments,
// which a camera's non-square pixels make elliptical), extended inward
// along its innermost slope and clipped where the light is, is moved over
// the grid to 3 x 3 places within a pixel; the variance per axis of where
// the window settles on it, about where the model is, is the term (in
// simulation 0.7-1.0 of the error, about 0.8 at the median).
// 0 where the window holds no clipped pixel. above: the patch's values
// over their levels (NaN: another blob's); brightest(r, c): the brightest
// plane at a patch pixel.
template <typename Brightest>
double ClipGridVariance(const cv::Mat& above, double sigma, const Eigen::Vector2d& centre,
                        double full_scale, const Brightest& brightest) {
  const GaussianWindow g(above.rows, above.cols, centre, sigma);
  std::vector<std::pair<Eigen::Vector2d, double>> unclipped;
  double clip_sum = 0.0;
  int clipped = 0;
  Eigen::Matrix2d moments = Eigen::Matrix2d::Zero();
  double weight_sum = 0.0;
  for (int r = g.r0; r <= g.r1; ++r)
    for (int c = g.c0; c <= g.c1; ++c) {
      const double a = above.ptr<double>(r)[c];
      if (std::isnan(a)) continue;
      const Eigen::Vector2d d(c - centre.x(), r - centre.y());
      if (brightest(r, c) >= full_scale) {
        clip_sum += a;
        ++clipped;
      } else {
        unclipped.emplace_back(d, a);
      }
      const double w = g.At(r, c) * std::max(a, 0.0);
      moments += w * d * d.transpose();
      weight_sum += w;
    }
  if (clipped == 0 || !(weight_sum > 0.0)) return 0.0;
  // Distances in the moments' metric, scaled to their mean radius.
  moments /= weight_sum;
  if (!(moments.determinant() > 0.0)) return 0.0;
  const Eigen::Matrix2d metric = moments.inverse() * (0.5 * moments.trace());
  const double m_uu = metric(0, 0), m_uv = metric(0, 1) + metric(1, 0),
               m_vv = metric(1, 1);
  auto distance = [&](double du, double dv) {
    return std::sqrt(std::max(0.0, m_uu * du * du + m_uv * du * dv + m_vv * dv * dv));
  };
  std::vector<std::pair<double, double>> samples;
  for (const auto& [d, a] : unclipped) samples.emplace_back(distance(d.x(), d.y()), a);
  const ClippedProfile profile(samples, clip_sum / clipped);
  if (!profile.ok()) return 0.0;
  // Where the window settles on the model at each place: one Newton step of
  // its fixed point from the place (the window's linearisation, as its
  // noise's below), exact to the error's square, which is 1e-4 of a pixel.
  // 3 x 3 places a third of a pixel apart: a mean square over a pixel's
  // period, exact for its first harmonic as 4 x 4 are, in 9/16 of the time.
  constexpr int kPlaces = 3;
  const double inverse_s2 = 1.0 / (sigma * sigma);
  // The model's reach along each axis: its distance's ellipse's extent.
  const Eigen::Matrix2d inverse = metric.inverse();
  const double reach_u = profile.reach_px() * std::sqrt(std::max(0.0, inverse(0, 0))),
               reach_v = profile.reach_px() * std::sqrt(std::max(0.0, inverse(1, 1)));
  double sum = 0.0;
  for (int i = 0; i < kPlaces; ++i)
    for (int j = 0; j < kPlaces; ++j) {
      const Eigen::Vector2d place =
          centre + Eigen::Vector2d((i + 0.5) / kPlaces - 0.5, (j + 0.5) / kPlaces - 0.5);
      const GaussianWindow w(above.rows, above.cols, place, sigma);
      const int r0 = std::max(w.r0, static_cast<int>(std::floor(place.y() - reach_v))),
                r1 = std::min(w.r1, static_cast<int>(std::ceil(place.y() + reach_v))),
                c0 = std::max(w.c0, static_cast<int>(std::floor(place.x() - reach_u))),
                c1 = std::min(w.c1, static_cast<int>(std::ceil(place.x() + reach_u)));
      double f_u = 0.0, f_v = 0.0, slope_u = 0.0, slope_v = 0.0;
      for (int r = r0; r <= r1; ++r) {
        const double* a = above.ptr<double>(r);
        const double dv = r - place.y(), g_v = w.along_v[r - w.r0];
        for (int c = c0; c <= c1; ++c) {
          if (std::isnan(a[c])) continue;
          const double du = c - place.x();
          const double gw = g_v * w.along_u[c - w.c0] * profile.At(distance(du, dv));
          f_u += gw * du;
          f_v += gw * dv;
          slope_u += gw * (1.0 - du * du * inverse_s2);
          slope_v += gw * (1.0 - dv * dv * inverse_s2);
        }
      }
      if (slope_u > 0.0 && slope_v > 0.0)
        sum += (f_u / slope_u) * (f_u / slope_u) + (f_v / slope_v) * (f_v / slope_v);
    }
  return sum / (2.0 * kPlaces * kPlaces);
}

template <typename Pixel>
WindowedCentroidResult Windowed(const BandCrop& crop, int k, double background,
                                double sigma, const Eigen::Vector2d& start,
                                const PhotometryContext& x, WindowedSignal signal) {
  const bool excess = signal == WindowedSignal::kExcess;
  // The excess is the window's signal, the weakest channel its noise's level.
  const cv::Mat& channel = excess ? crop.excess : crop.channel;
  const cv::Mat& labels = *crop.labels;
  const cv::Point origin = crop.rect.tl();
  WindowedCentroidResult out;
  auto own = [&](int label) { return label == 0 || label == k; };
  // The ring's level holds at start; the map says how the water rises or
  // falls from there (on the coastal renders' slope a level window put the
  // lights 0.01-0.03 px up the slope, the range 15-32 ppm long).
  const BackgroundMap* map = excess ? nullptr : x.background_map;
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
  const bool exact =
      !excess && !crop.planes.empty() && x.plane_noise_bgr.maxCoeff() > 0.0;
  const Eigen::Vector3d& wp = x.plane_weights_bgr;
  auto at = [&](const cv::Mat& m, int rr, int cc) {
    return static_cast<double>(m.ptr<Pixel>(rr)[cc]);
  };
  // Each pixel's value over its level, over all the window can reach (it
  // settles within sigma of start): NaN where another blob is.
  const double reach = 4.0 * sigma + 2.0;
  const cv::Rect patch =
      cv::Rect(cv::Point(static_cast<int>(std::floor(start.x() - reach)),
                         static_cast<int>(std::floor(start.y() - reach))),
               cv::Point(static_cast<int>(std::ceil(start.x() + reach)) + 1,
                         static_cast<int>(std::ceil(start.y() + reach)) + 1)) &
      cv::Rect(0, 0, channel.cols, channel.rows);
  // The signal at a pixel, and the brightest plane it is made of (a patch
  // pixel): where that clips, the light's profile does.
  auto value = [&](int rr, int cc) {
    if (!exact) return at(channel, rr, cc);  // the excess, where it is the signal
    return wp[0] * at(crop.planes[0], rr, cc) + wp[1] * at(crop.planes[1], rr, cc) +
           wp[2] * at(crop.planes[2], rr, cc);
  };
  auto brightest = [&](int r, int c) {
    const int rr = r + patch.y, cc = c + patch.x;
    if (excess) return at(crop.channel, rr, cc) + at(crop.excess, rr, cc);
    if (!exact) return at(channel, rr, cc);
    double v = 0.0;
    for (int ch = 0; ch < 3; ++ch)
      if (wp[ch] > 0.0) v = std::max(v, at(crop.planes[ch], rr, cc));
    return v;
  };
  cv::Mat above(patch.size(), CV_64F);
  for (int r = 0; r < patch.height; ++r) {
    const int rr = r + patch.y;
    const int* label = labels.ptr<int>(rr);
    double* out_row = above.ptr<double>(r);
    for (int c = 0; c < patch.width; ++c) {
      const int cc = c + patch.x;
      out_row[c] = own(label[cc]) ? value(rr, cc) - level(rr, cc)
                                  : std::numeric_limits<double>::quiet_NaN();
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
  // Each pixel's noise at the settled window only: the channel's pixel,
  // each plane's, or the excess's two channels'.
  using Source = PixelVariance::Source;
  const PixelVariance pixel_variance(x, excess  ? Source::kExcess
                                        : exact ? Source::kPlanes
                                                : Source::kChannel);
  auto variance_at = [&](int r, int c) {
    const int rr = r + patch.y, cc = c + patch.x;
    if (excess) {
      const double values[3] = {at(crop.channel, rr, cc), at(crop.excess, rr, cc), 0.0};
      return pixel_variance(values);
    }
    const double values[3] = {exact ? at(crop.planes[0], rr, cc) : at(channel, rr, cc),
                              exact ? at(crop.planes[1], rr, cc) : 0.0,
                              exact ? at(crop.planes[2], rr, cc) : 0.0};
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
  // No pixel grid's term of CentroidSigma's kind: the window's sum has no
  // threshold's edge for the light's place on the grid to move (its bias on
  // the renders a third to a seventh of the thresholded centroid's,
  // docs/lights.md); a clipped core's knee is such an edge, and states its
  // own.
  const double var_clip =
      ClipGridVariance(above, sigma, centre - corner, x.full_scale, brightest);
  const double var_u = noise_u / (slope_u * slope_u) + var_clip,
               var_v = noise_v / (slope_v * slope_v) + var_clip;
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
                                        const PhotometryContext& x,
                                        WindowedSignal signal) {
  return crop.channel.depth() == CV_8U
             ? Windowed<std::uint8_t>(crop, k, background, window_sigma_px, start, x,
                                      signal)
             : Windowed<std::uint16_t>(crop, k, background, window_sigma_px, start, x,
                                       signal);
}

}  // namespace dockbench::lights::internal

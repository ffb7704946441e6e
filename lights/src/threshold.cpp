#include "dockbench/lights/threshold.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "mask_rows.h"
#include "median.h"

namespace dockbench::lights {

const char* ChannelModeName(ChannelMode mode) {
  switch (mode) {
    case ChannelMode::kAuto:
      return "auto";
    case ChannelMode::kGray:
      return "gray";
    case ChannelMode::kBlue:
      return "blue";
    case ChannelMode::kGreen:
      return "green";
    case ChannelMode::kRed:
      return "red";
    case ChannelMode::kMax:
      return "max";
    case ChannelMode::kWeights:
      return "weights";
  }
  return "?";
}

bool ChannelSelection::Validate(std::string* error) const {
  if (!weights_bgr.allFinite() || (weights_bgr.array() < 0).any() ||
      weights_bgr.sum() <= 0.0) {
    if (error) *error = "channel weights: must be finite, >= 0, not all zero";
    return false;
  }
  return true;
}

Eigen::Vector3d PlaneWeights(const ChannelSelection& selection) {
  switch (selection.mode) {
    case ChannelMode::kGray:
      return Eigen::Vector3d(0.114, 0.587, 0.299);
    case ChannelMode::kAuto:
    case ChannelMode::kWeights:
      return selection.weights_bgr / selection.weights_bgr.sum();
    case ChannelMode::kBlue:
    case ChannelMode::kGreen:
    case ChannelMode::kRed:
    case ChannelMode::kMax:
      break;
  }
  return Eigen::Vector3d::Zero();
}

cv::Mat SelectChannel(const cv::Mat& image, const ChannelSelection& s,
                      const std::vector<cv::Mat>* bgr_planes) {
  if (image.channels() == 1) return image;
  cv::Mat out;
  if (s.mode == ChannelMode::kGray) {
    cv::cvtColor(image, out, cv::COLOR_BGR2GRAY);
    return out;
  }
  std::vector<cv::Mat> own;
  if (!bgr_planes) {
    cv::split(image, own);
    bgr_planes = &own;
  }
  const std::vector<cv::Mat>& planes = *bgr_planes;
  if (s.mode == ChannelMode::kBlue || s.mode == ChannelMode::kGreen ||
      s.mode == ChannelMode::kRed) {
    out = planes[s.mode == ChannelMode::kBlue    ? 0
                 : s.mode == ChannelMode::kGreen ? 1
                                                 : 2];
  } else if (s.mode == ChannelMode::kMax) {
    out = cv::max(cv::max(planes[0], planes[1]), planes[2]);
  } else {
    // Two addWeighted passes on the planes: 4x faster than cv::transform,
    // which works in float per pixel. Each rounds; the windowed centroid
    // weighs the planes' own sum (windowed_centroid.cpp).
    const Eigen::Vector3d w = PlaneWeights(s);
    cv::addWeighted(planes[0], w[0], planes[1], w[1], 0.0, out);
    cv::addWeighted(out, 1.0, planes[2], w[2], 0.0, out);
  }
  return out;
}

bool ThresholdOptions::Validate(std::string* error) const {
  if (window_px < 0 || window_px > 100000) {
    if (error)
      *error = "threshold window: must be 0 (automatic) or a positive size in px";
    return false;
  }
  if (!(percent >= 0.0 && percent < 1000.0) ||
      !(floor_sigmas >= 0.0 && floor_sigmas < 1000.0)) {
    if (error) *error = "threshold percent / floor sigmas: must be finite and >= 0";
    return false;
  }
  return true;
}

namespace {

// The upper median (the value at index n / 2 in sorted order, as
// internal::UpperMedian gives) of n samples counted in an 8-bit histogram.
int HistogramMedian(const std::array<int, 256>& histogram, int n) {
  int below = 0;
  for (int v = 0; v < 256; ++v) {
    below += histogram[v];
    if (below > n / 2) return v;
  }
  return 255;
}

// Median and robust sigma of every step-th pixel of a tile, into reused
// buffers (the 64 tiles of a frame cost about as much as the frame's own
// estimate). An 8-bit tile is counted in a histogram, whose median and MAD
// are the sorted samples' exactly, at a tenth of nth_element's cost on a
// frame's 26 000 samples.
void TileStats(const cv::Mat& tile, int step, std::vector<float>* samples, double* median,
               double* sigma) {
  if (tile.depth() == CV_8U) {
    std::array<int, 256> histogram{};
    int n = 0;
    for (int r = step / 2; r < tile.rows; r += step) {
      const std::uint8_t* row = tile.ptr<std::uint8_t>(r);
      for (int c = step / 2; c < tile.cols; c += step, ++n) ++histogram[row[c]];
    }
    if (n == 0) {  // a tile or image smaller than the sampling step
      *median = *sigma = 0.0;
      return;
    }
    const int m = HistogramMedian(histogram, n);
    std::array<int, 256> deviations{};
    for (int v = 0; v < 256; ++v) deviations[std::abs(v - m)] += histogram[v];
    *median = m;
    *sigma = std::max(0.5, 1.4826 * HistogramMedian(deviations, n));
    return;
  }
  samples->clear();
  for (int r = step / 2; r < tile.rows; r += step) {
    const std::uint16_t* row = tile.ptr<std::uint16_t>(r);
    for (int c = step / 2; c < tile.cols; c += step) samples->push_back(row[c]);
  }
  if (samples->empty()) {
    *median = *sigma = 0.0;
    return;
  }
  *median = internal::UpperMedian(samples);
  for (auto& x : *samples) x = std::abs(x - static_cast<float>(*median));
  *sigma = std::max(0.5, 1.4826 * internal::UpperMedian(samples));
}

// The absolute differences of every step-th pixel and its right-hand
// neighbour, counted by whole value into *counts (the last bin holds the
// larger ones), and each pair's sum into the same bin of *sums, pairs with a
// clipped pixel left out; returns their number.
template <typename Pixel>
int CountDifferences(const cv::Mat& channel, int step, Pixel clipped,
                     std::vector<int>* counts, std::vector<double>* sums) {
  const int top = static_cast<int>(counts->size()) - 1;
  int n = 0;
  for (int r = step / 2; r < channel.rows; r += step) {
    const Pixel* row = channel.ptr<Pixel>(r);
    for (int c = step / 2; c + 1 < channel.cols; c += step) {
      const Pixel a = row[c], b = row[c + 1];
      if (a == 0 || b == 0 || a == clipped || b == clipped) continue;
      const int k = std::min(top, std::abs(static_cast<int>(a) - static_cast<int>(b)));
      ++(*counts)[k];
      (*sums)[k] += static_cast<double>(a) + b;
      ++n;
    }
  }
  return n;
}

// The background statistics' grid: every 4th pixel, every 8th above a
// megapixel.
int SampleStep(const cv::Mat& channel) { return channel.total() > 1000000 ? 8 : 4; }

// The variance of a unit Gaussian cut at +-z, over its whole variance.
double CutGaussianVarianceShare(double z) {
  const double density = std::exp(-0.5 * z * z) / std::sqrt(2.0 * M_PI);
  return 1.0 - 2.0 * z * density / std::erf(z / std::sqrt(2.0));
}

// MeasurePixelNoise: a robust start from the whole differences' median
// (each count k spread evenly over [k - 0.5, k + 0.5), 0 over [0, 0.5)),
// then, twice over, the RMS of the differences within 3.5 of the last
// sigma, the cut's edge at K + 0.5 for whole counts up to K; the level is
// the mean of the pairs inside the last cut.
PixelNoiseEstimate PixelNoise(const cv::Mat& channel, int step) {
  const bool eight = channel.depth() == CV_8U;
  std::vector<int> counts(eight ? 256 : 4096, 0);
  std::vector<double> sums(counts.size(), 0.0);
  const int n =
      eight ? CountDifferences<std::uint8_t>(channel, step, 255, &counts, &sums)
            : CountDifferences<std::uint16_t>(channel, step, 65535, &counts, &sums);
  if (n == 0) return {};
  const double half = 0.5 * n;
  double below = 0.0, median = counts.size() - 1.0;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    if (below + counts[k] >= half) {
      const double lo = k == 0 ? 0.0 : k - 0.5, width = k == 0 ? 0.5 : 1.0;
      median = lo + width * (half - below) / counts[k];
      break;
    }
    below += counts[k];
  }
  // The last bin holds every larger difference: never inside the cut.
  const int top = static_cast<int>(counts.size()) - 2;
  double sigma_d = 1.4826 * median, level = 0.0;
  for (int pass = 0; pass < 2; ++pass) {
    const int cut = std::clamp(static_cast<int>(std::floor(3.5 * sigma_d + 0.5)), 1, top);
    double sum = 0.0, inside = 0.0, pairs_sum = 0.0;
    for (int k = 0; k <= cut; ++k) {
      sum += static_cast<double>(counts[k]) * k * k;
      inside += counts[k];
      pairs_sum += sums[k];
    }
    const double variance = sum / inside;
    if (!(variance > 0.0)) return {};
    sigma_d = std::sqrt(variance / CutGaussianVarianceShare((cut + 0.5) / sigma_d));
    level = pairs_sum / (2.0 * inside);
  }
  return {sigma_d / std::sqrt(2.0), level};
}

}  // namespace

BackgroundStats EstimateBackground(const cv::Mat& channel) {
  // A coarse grid is enough for a median and a MAD, and keeps this stage
  // far below the threshold's cost.
  BackgroundStats stats;
  if (channel.empty()) return stats;
  std::vector<float> samples;
  TileStats(channel, SampleStep(channel), &samples, &stats.median, &stats.sigma);
  return stats;
}

PixelNoiseEstimate MeasurePixelNoise(const cv::Mat& channel) {
  return channel.empty() ? PixelNoiseEstimate{}
                         : PixelNoise(channel, SampleStep(channel));
}

double EstimatePixelNoise(const cv::Mat& channel) {
  return MeasurePixelNoise(channel).sigma;
}

namespace {

constexpr int kTiles = 8;

// The floor of each tile, in the channel's units, rounded down (a pixel p,
// an integer, is above a floor f exactly when p > floor(f)). Returns false
// when every tile has the frame's floor, which the caller then applies as
// one number.
bool FloorGrid(const cv::Mat& channel, const ThresholdOptions& o,
               const BackgroundStats& background, cv::Mat* grid, double* frame_level) {
  const double full_scale = channel.depth() == CV_8U ? 255.0 : 65535.0;
  const double frame_floor = background.median + o.floor_sigmas * background.sigma;
  auto level = [&](double f) { return std::clamp(std::floor(f), 0.0, full_scale); };
  *frame_level = level(frame_floor);
  if (!o.local_floor || channel.cols < 4 * kTiles || channel.rows < 4 * kTiles)
    return false;
  const int step = std::max(2, std::min(channel.cols, channel.rows) / (kTiles * 12));
  std::array<double, kTiles * kTiles> medians, sigmas;
  std::vector<float> samples;
  for (int ty = 0; ty < kTiles; ++ty)
    for (int tx = 0; tx < kTiles; ++tx) {
      const int x0 = tx * channel.cols / kTiles, x1 = (tx + 1) * channel.cols / kTiles;
      const int y0 = ty * channel.rows / kTiles, y1 = (ty + 1) * channel.rows / kTiles;
      TileStats(channel(cv::Range(y0, y1), cv::Range(x0, x1)), step, &samples,
                &medians[ty * kTiles + tx], &sigmas[ty * kTiles + tx]);
    }
  grid->create(kTiles, kTiles, channel.type());
  bool uniform = true;
  std::vector<double> m, s;
  for (int ty = 0; ty < kTiles; ++ty)
    for (int tx = 0; tx < kTiles; ++tx) {
      m.clear();
      s.clear();
      for (int y = std::max(0, ty - 1); y <= std::min(kTiles - 1, ty + 1); ++y)
        for (int x = std::max(0, tx - 1); x <= std::min(kTiles - 1, tx + 1); ++x) {
          m.push_back(medians[y * kTiles + x]);
          s.push_back(sigmas[y * kTiles + x]);
        }
      // The noise no less than the frame's: a flat tile of an 8-bit frame
      // has a MAD of 0 counts, and a floor there would let every faint halo
      // fringe through.
      const double local =
          internal::UpperMedian(&m) +
          o.floor_sigmas * std::max(background.sigma, internal::UpperMedian(&s));
      const double tile_level = level(std::min(frame_floor, local));
      uniform = uniform && tile_level == *frame_level;
      if (channel.depth() == CV_8U)
        grid->at<std::uint8_t>(ty, tx) = static_cast<std::uint8_t>(tile_level);
      else
        grid->at<std::uint16_t>(ty, tx) = static_cast<std::uint16_t>(tile_level);
    }
  return !uniform;
}

// The floor per pixel into *floor when some tile's differs from the frame's
// (true); otherwise false with *floor untouched and *frame_level the one
// number that applies everywhere.
bool PerPixelFloor(const cv::Mat& channel, const ThresholdOptions& o,
                   const BackgroundStats& background, cv::Mat* floor,
                   double* frame_level) {
  cv::Mat grid;
  if (!FloorGrid(channel, o, background, &grid, frame_level)) return false;
  // Between tile centres the floor runs linearly (in the channel's own
  // depth: values between two tiles' floors, never above the frame's).
  cv::resize(grid, *floor, channel.size(), 0, 0, cv::INTER_LINEAR);
  return true;
}

}  // namespace

void LocalFloor(const cv::Mat& channel, const ThresholdOptions& o,
                const BackgroundStats& background, cv::Mat* floor) {
  double frame_level = 0.0;
  if (PerPixelFloor(channel, o, background, floor, &frame_level)) return;
  floor->create(channel.size(), channel.type());
  floor->setTo(cv::Scalar(frame_level));
}

namespace {

template <typename Pixel, typename Sum>
void ThresholdRows(const cv::Mat& channel, const cv::Mat& integral, int half,
                   double factor, const cv::Mat* floor_image, double floor_level,
                   cv::Mat* mask, cv::Mat* above_buffer) {
  const int rows = channel.rows, cols = channel.cols;
  // Rows without a pixel above the floor (most of them) are skipped whole.
  // (An OR per row: cv::reduce is 20x slower on 8-bit rows, and
  // cv::countNonZero costs more in its call than in the row.)
  cv::Mat& above = *above_buffer;
  // One number where every tile has the frame's floor (the usual frame):
  // comparing with a number costs a fraction of comparing with an image.
  if (floor_image)
    cv::compare(channel, *floor_image, above, cv::CMP_GT);
  else
    cv::compare(channel, floor_level, above, cv::CMP_GT);
  for (int r = 0; r < rows; ++r) {
    if (!internal::RowHasNonZero(above, r)) continue;
    const Pixel* in = channel.ptr<Pixel>(r);
    const std::uint8_t* is_above = above.ptr<std::uint8_t>(r);
    std::uint8_t* out = mask->ptr<std::uint8_t>(r);
    const int r0 = std::max(0, r - half), r1 = std::min(rows, r + half + 1);
    const Sum* top = integral.ptr<Sum>(r0);
    const Sum* bottom = integral.ptr<Sum>(r1);
    for (int c = 0; c < cols; ++c) {
      // Most of an underwater frame is dark: one comparison decides it.
      if (!is_above[c]) continue;
      const int c0 = std::max(0, c - half), c1 = std::min(cols, c + half + 1);
      const double sum = static_cast<double>(bottom[c1] - bottom[c0] - top[c1] + top[c0]);
      const double count = static_cast<double>((r1 - r0) * (c1 - c0));
      if (in[c] * count > sum * factor) out[c] = 255;
    }
  }
}

}  // namespace

cv::Mat BradleyRothThreshold(const cv::Mat& channel, const ThresholdOptions& o,
                             const BackgroundStats& background) {
  cv::Mat mask, integral, above, floor;
  BradleyRothThreshold(channel, o, background, &mask, &integral, &above, &floor);
  return mask;
}

void BradleyRothThreshold(const cv::Mat& channel, const ThresholdOptions& o,
                          const BackgroundStats& background, cv::Mat* mask,
                          cv::Mat* integral, cv::Mat* above, cv::Mat* floor_buffer) {
  mask->create(channel.size(), CV_8U);
  mask->setTo(cv::Scalar(0));
  const int window =
      o.window_px > 0 ? o.window_px : std::max(channel.cols, channel.rows) / 8;
  const int half = std::max(1, window / 2);
  const double factor = 1.0 + o.percent / 100.0;
  double frame_level = 0.0;
  const cv::Mat* floor = PerPixelFloor(channel, o, background, floor_buffer, &frame_level)
                             ? floor_buffer
                             : nullptr;
  if (channel.depth() == CV_8U && channel.total() < (1u << 23)) {
    cv::integral(channel, *integral, CV_32S);  // 255 * 2^23 px fits in int32
    ThresholdRows<std::uint8_t, std::int32_t>(channel, *integral, half, factor, floor,
                                              frame_level, mask, above);
  } else if (channel.depth() == CV_8U) {
    cv::integral(channel, *integral, CV_64F);
    ThresholdRows<std::uint8_t, double>(channel, *integral, half, factor, floor,
                                        frame_level, mask, above);
  } else {
    cv::integral(channel, *integral, CV_64F);
    ThresholdRows<std::uint16_t, double>(channel, *integral, half, factor, floor,
                                         frame_level, mask, above);
  }
}

}  // namespace dockbench::lights

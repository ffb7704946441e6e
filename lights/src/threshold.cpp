#include "dockbench/lights/threshold.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace dockbench::lights {

bool ChannelSelection::Validate(std::string* error) const {
  static const char* kModes[] = {"auto", "gray", "blue",   "green",
                                 "red",  "max",  "weights"};
  if (std::find(std::begin(kModes), std::end(kModes), mode) == std::end(kModes)) {
    if (error)
      *error = "channel: unknown mode '" + mode +
               "' (auto, gray, blue, green, red, max, weights)";
    return false;
  }
  if (!weights_bgr.allFinite() || (weights_bgr.array() < 0).any() ||
      weights_bgr.sum() <= 0.0) {
    if (error) *error = "channel weights: must be finite, >= 0, not all zero";
    return false;
  }
  return true;
}

cv::Mat SelectChannel(const cv::Mat& image, const ChannelSelection& s,
                      const std::vector<cv::Mat>* bgr_planes) {
  if (image.channels() == 1) return image;
  const std::string mode = s.mode == "auto" ? "weights" : s.mode;
  cv::Mat out;
  if (mode == "gray") {
    cv::cvtColor(image, out, cv::COLOR_BGR2GRAY);
    return out;
  }
  std::vector<cv::Mat> own;
  if (!bgr_planes) {
    cv::split(image, own);
    bgr_planes = &own;
  }
  const std::vector<cv::Mat>& planes = *bgr_planes;
  if (mode == "blue" || mode == "green" || mode == "red") {
    out = planes[mode == "blue" ? 0 : mode == "green" ? 1 : 2];
  } else if (mode == "max") {
    out = cv::max(cv::max(planes[0], planes[1]), planes[2]);
  } else {
    // Two addWeighted passes on the planes: 4x faster than cv::transform,
    // which works in float per pixel.
    const Eigen::Vector3d w = s.weights_bgr / s.weights_bgr.sum();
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

BackgroundStats EstimateBackground(const cv::Mat& channel) {
  std::vector<float> samples;
  // A coarse grid is enough for a median and a MAD, and keeps this stage
  // far below the threshold's cost.
  const int step = channel.total() > 1000000 ? 8 : 4;
  samples.reserve(static_cast<std::size_t>(channel.rows / step + 1) *
                  (channel.cols / step + 1));
  for (int r = step / 2; r < channel.rows; r += step)
    for (int c = step / 2; c < channel.cols; c += step)
      samples.push_back(channel.depth() == CV_8U ? channel.at<std::uint8_t>(r, c)
                                                 : channel.at<std::uint16_t>(r, c));
  BackgroundStats stats;
  if (samples.empty()) return stats;
  auto median_of = [](std::vector<float>& v) {
    auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return static_cast<double>(*mid);
  };
  stats.median = median_of(samples);
  for (auto& s : samples) s = std::abs(s - static_cast<float>(stats.median));
  stats.sigma = std::max(0.5, 1.4826 * median_of(samples));
  return stats;
}

namespace {

template <typename Pixel, typename Sum>
void ThresholdRows(const cv::Mat& channel, const cv::Mat& integral, int half,
                   double factor, double floor, cv::Mat* mask, cv::Mat* above_buffer) {
  const int rows = channel.rows, cols = channel.cols;
  // Rows without a pixel above the floor (most of them) are skipped whole.
  // (countNonZero per row: cv::reduce is 20x slower on 8-bit rows.)
  cv::Mat& above = *above_buffer;
  cv::compare(channel, floor, above, cv::CMP_GT);
  for (int r = 0; r < rows; ++r) {
    if (cv::countNonZero(above.row(r)) == 0) continue;
    const Pixel* in = channel.ptr<Pixel>(r);
    std::uint8_t* out = mask->ptr<std::uint8_t>(r);
    const int r0 = std::max(0, r - half), r1 = std::min(rows, r + half + 1);
    const Sum* top = integral.ptr<Sum>(r0);
    const Sum* bottom = integral.ptr<Sum>(r1);
    for (int c = 0; c < cols; ++c) {
      // Most of an underwater frame is dark: one comparison decides it.
      if (in[c] <= floor) continue;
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
  cv::Mat mask, integral, above;
  BradleyRothThreshold(channel, o, background, &mask, &integral, &above);
  return mask;
}

void BradleyRothThreshold(const cv::Mat& channel, const ThresholdOptions& o,
                          const BackgroundStats& background, cv::Mat* mask,
                          cv::Mat* integral, cv::Mat* above) {
  mask->create(channel.size(), CV_8U);
  mask->setTo(cv::Scalar(0));
  const int window =
      o.window_px > 0 ? o.window_px : std::max(channel.cols, channel.rows) / 8;
  const int half = std::max(1, window / 2);
  const double factor = 1.0 + o.percent / 100.0;
  const double floor = background.median + o.floor_sigmas * background.sigma;
  if (channel.depth() == CV_8U && channel.total() < (1u << 23)) {
    cv::integral(channel, *integral, CV_32S);  // 255 * 2^23 px fits in int32
    ThresholdRows<std::uint8_t, std::int32_t>(channel, *integral, half, factor, floor,
                                              mask, above);
  } else if (channel.depth() == CV_8U) {
    cv::integral(channel, *integral, CV_64F);
    ThresholdRows<std::uint8_t, double>(channel, *integral, half, factor, floor, mask,
                                        above);
  } else {
    cv::integral(channel, *integral, CV_64F);
    ThresholdRows<std::uint16_t, double>(channel, *integral, half, factor, floor, mask,
                                         above);
  }
}

}  // namespace dockbench::lights

// Bradley-Roth adaptive thresholding (Bradley and Roth 2007) for bright
// lights on a dark, unevenly lit background: a pixel is foreground when it
// is brighter than (1 + percent/100) times the mean of the window around it
// (the local mean from an integral image, O(1) per pixel whatever the
// window), and above an absolute floor that keeps flat noisy background out.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace dockbench::lights {

// Which single channel the detector works on: auto is gray for gray images,
// weights for colour; max is the largest channel.
enum class ChannelMode { kAuto, kGray, kBlue, kGreen, kRed, kMax, kWeights };
// "auto", "gray", "blue", "green", "red", "max", "weights".
const char* ChannelModeName(ChannelMode mode);

struct ChannelSelection {
  ChannelMode mode = ChannelMode::kAuto;
  // (B, G, R) weights for mode "weights"/"auto" on a colour image: suited to
  // blue and green LEDs under water, where red carries mostly background.
  Eigen::Vector3d weights_bgr = Eigen::Vector3d(0.5, 0.4, 0.1);

  bool Validate(std::string* error) const;
};

// The channel as a single-channel image of the input's depth (8 or 16 bit).
// bgr_planes: the colour image already split by cv::split, when the caller
// has it (the detector needs the planes too; splitting twice is waste).
cv::Mat SelectChannel(const cv::Mat& image, const ChannelSelection& selection,
                      const std::vector<cv::Mat>* bgr_planes = nullptr);
// The weight of each of a colour frame's B, G, R planes in that channel:
// zero where it is one plane or their maximum; gray as OpenCV's BGR2GRAY.
Eigen::Vector3d PlaneWeights(const ChannelSelection& selection);

struct ThresholdOptions {
  int window_px =
      0;  // side of the square window; 0: max(width, height) / 8 (Bradley's s)
  double percent = 15.0;  // Bradley's t
  // Absolute floor: background median + floor_sigmas * background noise
  // sigma (robust, from a subsample of the image), and lower where the
  // neighbourhood is darker: over a grid of 8 x 8 tiles, each tile's floor
  // is the same figure from the median and sigma of the 3 x 3 tiles around
  // it (the median of their medians and of their sigmas, so that a light
  // filling a tile does not lift it; the sigma no less than the frame's),
  // capped at the frame's. A bright
  // patch or a gradient over half the frame no longer hides dim far
  // lights in the darker half (LocalFloor, tests/lights).
  double floor_sigmas = 6.0;
  bool local_floor = true;

  bool Validate(std::string* error) const;
};

struct BackgroundStats {
  double median = 0.0;  // in the image's units
  // The frame's spread about its median, 1.4826 * MAD, at least half a
  // count: what a floor must clear, the scene's gradients included.
  double sigma = 0.0;
};

// Median and robust sigma of a subsample (a grid of every 4th pixel, every
// 8th above a megapixel).
BackgroundStats EstimateBackground(const cv::Mat& channel);

// A pixel's own noise on the same grid, from the differences of
// horizontally neighbouring pixels, in which the scene's slow variation
// cancels: their RMS over sqrt(2), the differences beyond 3.5 of their
// robust sigma (the absolute median's, a light's or an edge's) left out and
// the Gaussian's tails so cut put back. Whole counts' rounding is then part
// of the noise, as it is of every pixel a centroid sums (the absolute median
// of whole differences read the renders' 0.83 counts as 0.87 and erred
// -11 to +5 % at 0.5-1 count). Pairs with a clipped pixel (0 or full scale)
// are left out: they have no noise. 0 without pairs, or on a noiseless
// channel. An unkeyed detection's windowed centroids use it, and a keyed
// one's excess centroids that of their two channels (detect.h).
double EstimatePixelNoise(const cv::Mat& channel);

// The same sigma, and the mean level of the pixels it was measured on: a
// sensor's noise grows with its signal (read noise and shot noise), so a
// light on water brighter than that level has more noise than sigma says.
struct PixelNoiseEstimate {
  double sigma = 0.0;
  double level = 0.0;
};
PixelNoiseEstimate MeasurePixelNoise(const cv::Mat& channel);

// The floor per pixel (ThresholdOptions), in the channel's depth: a pixel
// is above it when its value is greater. The frame's floor everywhere
// without local_floor.
void LocalFloor(const cv::Mat& channel, const ThresholdOptions& options,
                const BackgroundStats& background, cv::Mat* floor);

// CV_8U mask (255 = foreground) of a CV_8U or CV_16U single-channel image.
cv::Mat BradleyRothThreshold(const cv::Mat& channel, const ThresholdOptions& options,
                             const BackgroundStats& background);
// The same into *mask, with the integral image and the above-floor mask in
// the given buffers: a caller that keeps them across frames of one size
// (FramePipeline) touches no fresh memory per frame.
void BradleyRothThreshold(const cv::Mat& channel, const ThresholdOptions& options,
                          const BackgroundStats& background, cv::Mat* mask,
                          cv::Mat* integral, cv::Mat* above, cv::Mat* floor);

}  // namespace dockbench::lights

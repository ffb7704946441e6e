// The water's level over the frame (private to the detector): SExtractor's
// background mesh. A windowed centroid subtracts one level, measured on a
// ring about the blob; where the water brightens across the window (towards
// the lit surface, the vignetting's centre, the backscatter's cone) that
// level is too low on one side and too high on the other, and the window's
// centre is drawn up the slope. docs/lights.md, "The water's slope".
#pragma once

#include <opencv2/core.hpp>

namespace dockbench::lights::internal {

class BackgroundMap {
 public:
  BackgroundMap() = default;
  // channel: 8 or 16-bit, one plane, and integral its cv::integral (CV_32S
  // or CV_64F, the threshold's); foreground: CV_8U of its size, non-zero
  // where a light (or any thresholded structure) is, which no tile counts.
  // Each tile of about kTilePx square holds the mean of its unmasked pixels.
  // A tile that is mostly masked takes its neighbours' median; one that
  // stands more than pixel_noise (a pixel's, in counts) from the 3 x 3
  // median of the tiles about it, a halo's lift below the threshold, takes
  // that median, as SExtractor filters its mesh.
  BackgroundMap(const cv::Mat& channel, const cv::Mat& integral,
                const cv::Mat& foreground, double pixel_noise);

  bool empty() const { return levels_.empty(); }
  // The level at a pixel of channel: bilinear between the tiles' centres,
  // the outer tiles' slope carried on to the frame's edge.
  double At(double u, double v) const;

  static constexpr int kTilePx = 48;

 private:
  cv::Mat levels_;  // CV_32F, one per tile
  double tile_w_ = 1.0, tile_h_ = 1.0;
};

}  // namespace dockbench::lights::internal

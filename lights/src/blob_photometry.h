// The photometry of one connected component of the detector's mask (private
// to the detector): its peak, centroid and centroid sigma, flux, colour and
// shape, from its pixels in a band's crop.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "dockbench/lights/detect.h"

namespace dockbench::lights::internal {

class BackgroundMap;

// A band's crop of every image the photometry reads, all of one depth (8 or
// 16 bit) but the labels.
struct BandCrop {
  cv::Rect rect;                    // the crop, in region pixels
  cv::Mat channel;                  // the detection channel (keyed: the weakest other)
  cv::Mat excess;                   // keyed: the light's channel over the weakest
  std::vector<cv::Mat> planes;      // B, G, R of a colour frame; empty otherwise
  const cv::Mat* labels = nullptr;  // CV_32S components of the band's mask
  cv::Point offset;                 // crop pixels to image pixels
};

// What the photometry needs of the frame and the options.
// A keyed LED's core stands this far (fraction of full scale) above its
// surroundings in the weakest channel when it saturates into white, as every
// light of the pool footage does (core 200-255 against a halo of 90-150); a
// rendered LED of one pure colour has a flat weakest channel, no core shape.
constexpr double kMinCoreContrast = 0.25;

struct PhotometryContext {
  bool colour = false, colour_keyed = false;
  double full_scale = 255.0;
  double background_median = 0.0;  // the frame's, a fallback for the local one
  // The frame's spread (BackgroundStats::sigma), which the centroids' noise
  // terms take for each pixel's noise: it is the frame's MAD their sigmas
  // were measured against (docs/lights.md, "A bright light's noise").
  double sigma_n = 0.0;
  // A pixel's own noise (MeasurePixelNoise, threshold.h): the windowed
  // centroid's, whose window weighs mostly water, and the mean level it was
  // measured on (its shot noise is that level's).
  double pixel_noise = 0.0;
  double pixel_noise_level = 0.0;
  // Keyed: LightDetection::excess_noise, the excess centroid's (0: the
  // frame's spread in each of its two channels), and the light's and the
  // weakest channel's read noise, the windowed excess centroid's (each
  // pixel's shot noise added at its values).
  double excess_noise = 0.0;
  double light_read_noise = 0.0, weakest_read_noise = 0.0;
  double shot_noise = 0.0;  // sigma at full scale, a fraction of it
  // Each plane's weight in the channel of a colour frame (a weighted or gray
  // channel); zero where the channel is one plane, or their maximum.
  Eigen::Vector3d plane_weights_bgr = Eigen::Vector3d::Zero();
  // Each plane's pixel noise and the level it was measured on, for the
  // windowed centroid, which weighs the planes' weighted sum instead of the
  // rounded channel; zero: it weighs the channel.
  Eigen::Vector3d plane_noise_bgr = Eigen::Vector3d::Zero();
  Eigen::Vector3d plane_noise_level_bgr = Eigen::Vector3d::Zero();
  double min_peak_excess = 0.0;  // keyed: a fraction of full scale
  double centroid_sigma_floor_px = 0.0;
  double max_elongation = 0.0;
  cv::Rect live;  // the region inside its dead edge bands, region pixels
  // Unkeyed: the water's level over the region (background_map.h), whose
  // slope the windowed centroid subtracts; none, a level window.
  const BackgroundMap* background_map = nullptr;
  // MeasureBlob ends with CentreOnCore for a keyed blob; the detector turns
  // this off and calls CentreOnCore on the blobs it accepts (the dozens of
  // rim slivers a frame rejects need no core).
  bool centre_on_core = true;
};

struct Photometry {
  // Set when the blob is rejected, which is before its centroid is measured:
  // the component's plain centroid is all there is.
  const char* rejected = nullptr;
  // For the shape test and the key's area test: a disc cut by the edge has
  // elongation 1 and the area of itself with its mirror image.
  double shape_elongation = 1.0;
  int completed_area_px = 0;
};

// A pixel's shot-noise variance at value, beyond the frame's sigma_n.
double ShotVariance(const PhotometryContext& x, double value);
// The read noise's variance in a pixel noise measured on pixels of mean
// level (MeasurePixelNoise's sigma and level): the noise less that level's
// shot noise, never below zero.
double ReadVariance(const PhotometryContext& x, double noise, double level);

// The plane (B 0, G 1, R 2) of a colour key's light colour; -1 for another name.
int ColourIndex(const std::string& colour);
// A colour key's channels of B, G, R planes: the weaker of the two channels
// other than the light's, the light's excess over it (saturating at 0), where
// the light's channel is bright (min_level), and the keyed pixels (bright
// and an excess of min_excess). The detection's mask and the second look's
// window are both made so.
void KeyChannels(const std::vector<cv::Mat>& planes, const ColourKeyOptions& key,
                 double full_scale, cv::Mat* weakest, cv::Mat* excess, cv::Mat* bright,
                 cv::Mat* keyed);

// The part of `region` inside its dead edge bands: columns (rows) from each
// edge whose brightest pixel stays under dead_level in every channel (the
// black border of analogue video), at most a quarter of the region per side.
cv::Rect LiveRegion(const cv::Mat& region, double dead_level);

// Measures component k of *crop.labels into *b, whose bbox (crop pixels)
// and area are the component's on entry; the centroid comes out in image
// pixels, the bbox stays in crop pixels.
Photometry MeasureBlob(const BandCrop& crop, int k, const PhotometryContext& context,
                       Blob* b);

// A measured keyed blob's centre moved to its LED core's, apart from a rim or
// bracket the core touches (core_centre.h), and its sigma raised by what
// pulled it; b's centroid in image pixels, its bbox in crop pixels. A core
// no brighter than a quarter of full scale above the blob's surroundings in
// the weakest channel keeps the centroid.
void CentreOnCore(const BandCrop& crop, int k, const PhotometryContext& context, Blob* b);

}  // namespace dockbench::lights::internal

// Light extraction from one image: channel selection, Bradley-Roth adaptive
// threshold (threshold.h), connected components (OpenCV), per-blob
// photometry, rejection by area and shape, and merging of the fragments of
// one light.
//
// Centroids are intensity-weighted over the blob and its faint rim, after
// subtracting the local background (the median of a ring of pixels around
// the blob), in OpenCV's pixel convention (centre of the top-left pixel is
// (0, 0)). Each blob carries the standard deviation of its centroid
// predicted from the image noise:
//   var(u) = sum_i var_i (u_i - u)^2 / (sum_i w_i)^2,
// var_i the frame's noise (sigma_noise^2, measured on the background) plus
// the pixel's shot noise (shot_noise), and a pixel-grid term, floored at
// centroid_sigma_floor_px for what the noise model leaves out
// (blob asymmetry, saturation, perspective); the pose covariance uses it.
// A small unkeyed light's centroid is then taken again through a Gaussian
// window over every pixel around it, which has no threshold edge to move
// with the pixel grid; its sigma is the window's, from the pixel noise
// (EstimatePixelNoise, threshold.h), and, where the light clips, the grid's
// error of its clipped profile. A keyed light's centre is its core's; a
// pure-colour one's that of its colour's excess, through the same window
// where it is small, weighed by the two channels' pixel noise
// (LightDetection::excess_noise and the read noises).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dockbench/lights/threshold.h"
#include "dockbench/pose/outcome.h"

namespace dockbench::lights {

struct Blob {
  Eigen::Vector2d centroid_px = Eigen::Vector2d::Zero();
  double centroid_sigma_px = 0.0;
  int area_px = 0;          // thresholded pixels
  double flux = 0.0;        // background-subtracted sum, channel units
  double peak = 0.0;        // brightest pixel, channel units
  bool saturated = false;   // a pixel at the full scale of the image
  double elongation = 1.0;  // sqrt of the ratio of the second moments' eigenvalues
  double fill = 1.0;        // area / bounding-box area
  cv::Rect bbox;
  // Mean background-subtracted colour over the blob, (B, G, R); for a gray
  // image all three are the gray level.
  Eigen::Vector3d colour_bgr = Eigen::Vector3d::Zero();
  int fragments = 1;  // >1 when merged from several components
  // The blob touches the edge of the image (or region of interest): part of
  // the light may lie outside, so its centroid is biased inwards; its sigma
  // is raised to a quarter of its radius. A disc cut by an edge is elongated
  // along it and small: when such a blob with its mirror image across the
  // edge is round (the disc it may have been), that union is what the shape
  // test (max_elongation) and the colour key's area test judge.
  bool border_cut = false;
  // Found by the second look (second_look.h) where the pose put a light the
  // detection had not given, not by the detection itself.
  bool found_at_prediction = false;
};

struct RejectedBlob {
  Blob blob;
  // "too small", "too large", "weakly coloured", "elongated", "irregular", ...
  std::string reason;
};

enum class MergeMethod {
  kNone,
  // Merge components closer than merge_factor * (r1 + r2) (r = sqrt(area / pi)).
  kDistance,
  // The paper's rule: when there are more blobs than expected_lights, k-means
  // on the centroids (flux-weighted) into expected_lights clusters.
  kKMeans,
};
// "none", "distance", "kmeans".
const char* MergeMethodName(MergeMethod method);

// Colour keying, for coloured lights beside bright neutral clutter (a white
// funnel, sunlit sand, a rim glint): a pixel belongs to a light when the
// light's channel is near full scale AND exceeds the weakest other channel
// by a margin. On the pool footage (docs/lights.md) the LEDs' saturated
// blue halos pass (B 240-255, B - R 60-150) and the white funnel (B - R
// near 0) and its dimmer cyan interior (B 190-205) do not. The LEDs' cores
// saturate to white; holes of a keyed blob that are bright in the light's
// channel are filled, so a light is one disc, not a ring. A halo that runs
// onto a bright rim leaves a U open towards it, too elongated for a light:
// the white core (every channel near min_level) wholly inside the U's convex
// hull completes it. The centroid is
// weighed in the weakest other channel (red for blue), which rises only in
// the core. Replaces the adaptive threshold when set; a gray image keeps the
// threshold (LightDetection::colour_keyed says which ran).
struct ColourKeyOptions {
  std::string colour;       // "" (off), "blue", "green" or "red"
  double min_level = 0.90;  // the light's channel, fraction of full scale
  double min_excess =
      0.20;  // light channel minus the weakest other, fraction of full scale
  // Keyed blobs smaller than this fraction of the frame's largest are
  // rejected: lights of one station at one range differ in area by a few
  // times, the blue-lit slivers of rim beside them by a hundred. Keyed blobs
  // are not merged (each light is one filled disc).
  double min_area_fraction = 0.05;
  // A keyed blob must hold a pixel whose excess reaches this (fraction of
  // full scale), as hysteresis thresholding does: a light's halo is strongly
  // coloured somewhere, a near-white structure that crosses min_excess by
  // a few levels is not. On the pool footage (all 300 frames) every LED's
  // strongest pixel has B - R >= 92 (0.36), the cyan-white funnel patches
  // that pass the key at most 78 (0.31).
  double min_peak_excess = 0.33;

  // The key chosen for the user (--colour-key auto): a frame where it finds
  // no usable light (none at all, or only components its tests refused) is
  // detected again by the adaptive threshold, as with the key off (a
  // render's LEDs, a camera without the halo's colour); so is one where it
  // finds fewer than a pose needs, of one pure colour (no white core), and
  // the threshold's detection stands when it holds a blob on each keyed
  // light's centre and more lights (a pure-colour light keyed only in its
  // clipped middle as it nears).
  bool fall_back_to_threshold = false;
  bool enabled() const { return !colour.empty(); }
  bool Validate(std::string* error) const;
};

struct DetectorOptions {
  ChannelSelection channel;
  ColourKeyOptions colour_key;
  ThresholdOptions threshold;
  int min_area_px = 2;
  // 0: 5 % of the region's area.
  int max_area_px = 0;
  double max_elongation = 4.0;
  double min_fill = 0.25;
  MergeMethod merge = MergeMethod::kDistance;
  double merge_factor = 1.5;
  int expected_lights = 0;  // for kKMeans
  double centroid_sigma_floor_px = 0.02;
  // The sensor's shot noise: a pixel's sigma at full scale (a fraction of
  // full scale), its variance proportional to the pixel's level, beyond the
  // frame's noise measured on the background. 0: the background's noise
  // everywhere (a bright light's flanks are then stated too quiet).
  double shot_noise = 0.0;
  // Region of interest (e.g. a detector's bounding box); empty: whole image.
  cv::Rect roi;

  bool Validate(std::string* error) const;
};

enum class DetectionStatus {
  kOk,
  kInvalidOptions,  // DetectorOptions::Validate failed
  kInvalidImage,    // empty, wrong depth or channel count
  kInvalidRoi,      // region of interest not inside the image
  kNoLights,        // nothing above the threshold (all-black or flat frame)
  kSaturated,       // most of the region at full scale: no usable blob
};
const char* DetectionStatusName(DetectionStatus status);
// Its shared outcome (pose/outcome.h).
Outcome OutcomeOf(DetectionStatus status);

struct LightDetection {
  DetectionStatus status = DetectionStatus::kOk;
  std::string message;
  std::vector<Blob> blobs;  // brightest (flux) first
  std::vector<RejectedBlob> rejected;
  BackgroundStats background;
  // The region searched (the region of interest, or the image) inside its
  // dead edge bands, in image pixels: where a light touching the edge is
  // border_cut.
  cv::Rect live;
  int components = 0;         // before rejection and merging
  bool colour = false;        // the input had three channels
  bool colour_keyed = false;  // the colour key made the mask (colour input only)
  // Keyed: a pixel's noise in the key's excess (the light's channel less the
  // weakest other), from each channel's own (EstimatePixelNoise,
  // threshold.h): what a pure-colour light's excess centroid weighs by. 0
  // unkeyed, or where a channel has no unclipped pairs. light_read_noise,
  // weakest_read_noise: each of the two channels' less the shot noise
  // (DetectorOptions::shot_noise) of the level it was measured on, for the
  // windowed excess centroid, which adds each pixel's own.
  double excess_noise = 0.0;
  double light_read_noise = 0.0, weakest_read_noise = 0.0;
};

// Buffers DetectLights reuses from one call to the next (frames of one size):
// without them each frame takes several MB of fresh pages, whose faults cost
// more than the thresholding itself (docs/benchmarks.md). One per thread.
struct DetectorWorkspace {
  std::vector<cv::Mat> planes;
  cv::Mat channel, weakest, excess, bright, mask, filled, integral, above, floor;
  cv::Mat map_mask, map_work;  // the mask with the lights' halos, for the water's map
  std::vector<std::vector<cv::Point>> outlines;
  std::vector<cv::Point> points, hull;
  cv::Mat core, inside, core_labels;
};

// image: CV_8U or CV_16U, 1 or 3 (BGR) channels.
LightDetection DetectLights(const cv::Mat& image, const DetectorOptions& options);
LightDetection DetectLights(const cv::Mat& image, const DetectorOptions& options,
                            DetectorWorkspace* workspace);

}  // namespace dockbench::lights

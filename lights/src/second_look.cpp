#include "dockbench/lights/second_look.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>

#include "blob_photometry.h"
#include "components.h"

namespace dockbench::lights {

std::optional<Blob> FindKeyedLightNear(const cv::Mat& image, const DetectorOptions& o,
                                       const LightDetection& detection,
                                       const Eigen::Vector2d& predicted_px,
                                       double radius_px) {
  const ColourKeyOptions& key = o.colour_key;
  if (detection.status != DetectionStatus::kOk || !detection.colour_keyed ||
      internal::ColourIndex(key.colour) < 0 || image.empty() ||
      (image.channels() != 3 && image.channels() != 4) || !predicted_px.allFinite() ||
      !(radius_px >= 1.0) || radius_px > 512.0)
    return std::nullopt;
  const cv::Rect full(0, 0, image.cols, image.rows);
  const cv::Rect roi = o.roi.area() > 0 ? o.roi & full : full;
  const double full_scale = image.depth() == CV_8U ? 255.0 : 65535.0;
  // The detection's dead bands, in region pixels.
  const cv::Rect live =
      (detection.live - roi.tl()) & cv::Rect(0, 0, roi.width, roi.height);
  const Eigen::Vector2d p = predicted_px - Eigen::Vector2d(roi.x, roi.y);
  if (!(std::abs(p.x()) < 1e6 && std::abs(p.y()) < 1e6)) return std::nullopt;
  const int R = static_cast<int>(std::ceil(radius_px));
  const cv::Rect window =
      cv::Rect(static_cast<int>(std::lround(p.x())) - R,
               static_cast<int>(std::lround(p.y())) - R, 2 * R + 1, 2 * R + 1) &
      live;
  if (window.width < 5 || window.height < 5) return std::nullopt;

  cv::Mat pixels = image(roi)(window);
  if (pixels.channels() == 4) cv::cvtColor(pixels, pixels, cv::COLOR_BGRA2BGR);
  std::vector<cv::Mat> planes;
  cv::split(pixels, planes);
  cv::Mat weakest, excess, bright, keyed, core;
  internal::KeyChannels(planes, key, full_scale, &weakest, &excess, &bright, &keyed);
  cv::compare(weakest, key.min_level * full_scale, core, cv::CMP_GE);
  cv::bitwise_and(core, bright, core);
  cv::bitwise_and(core, ~keyed, core);
  // Most windows hold no core at all (a light out of view behind the frame's
  // clutter, a prediction off the station).
  if (cv::countNonZero(core) == 0) return std::nullopt;
  // Interlaced video of a moving light combs its core into alternate rows
  // (the two fields, exposed 20 ms apart, shifted sideways); a vertical
  // closing joins them again. Here only: over the whole frame the closing
  // moved the centres of lights that were whole.
  cv::morphologyEx(core, core, cv::MORPH_CLOSE,
                   cv::getStructuringElement(cv::MORPH_RECT, cv::Size(1, 3)));

  cv::Mat labels, stats, centroids;
  const int n = internal::LabelComponents(core, &labels, &stats, &centroids);
  const Eigen::Vector2d centre = p - Eigen::Vector2d(window.x, window.y);
  // The largest core within the radius: the combing's stray rows and the
  // glints beside a light are smaller than its core.
  int best = 0;
  int best_area = 0;
  bool best_cut = false;
  for (int k = 1; k < n; ++k) {
    const int x = stats.at<int>(k, cv::CC_STAT_LEFT),
              y = stats.at<int>(k, cv::CC_STAT_TOP);
    const int w = stats.at<int>(k, cv::CC_STAT_WIDTH),
              h = stats.at<int>(k, cv::CC_STAT_HEIGHT);
    // Distances to the image's live edges (region pixels).
    const int left = window.x + x - live.x, top = window.y + y - live.y;
    const int right = live.x + live.width - (window.x + x + w);
    const int bottom = live.y + live.height - (window.y + y + h);
    // A patch that reaches a side of the window inside the image runs out of
    // it: structure (a rim, a funnel), or a light the window cuts.
    if ((x == 0 && left > 0) || (y == 0 && top > 0) ||
        (x + w == window.width && right > 0) || (y + h == window.height && bottom > 0))
      continue;
    if (stats.at<int>(k, cv::CC_STAT_AREA) < o.min_area_px) continue;
    const double d =
        (Eigen::Vector2d(centroids.at<double>(k, 0), centroids.at<double>(k, 1)) - centre)
            .norm();
    if (d <= radius_px && stats.at<int>(k, cv::CC_STAT_AREA) > best_area) {
      best_area = stats.at<int>(k, cv::CC_STAT_AREA);
      best = k;
      // A core at the image's edge, or within 2 px of it (analogue video's
      // last columns are dimmer: the pool footage's last has red 180-210
      // inside a saturated core), is a light the edge may cut.
      best_cut = std::min({left, top, right, bottom}) < 2;
    }
  }
  if (best == 0) return std::nullopt;

  // The light: its core and the keyed pixels within a core's radius and two
  // pixels of the core's box (its halo, however the combing broke it up).
  const cv::Rect core_box(
      stats.at<int>(best, cv::CC_STAT_LEFT), stats.at<int>(best, cv::CC_STAT_TOP),
      stats.at<int>(best, cv::CC_STAT_WIDTH), stats.at<int>(best, cv::CC_STAT_HEIGHT));
  const int grow = 2 + static_cast<int>(std::ceil(
                           std::sqrt(stats.at<int>(best, cv::CC_STAT_AREA) / M_PI)));
  const cv::Rect halo_box =
      cv::Rect(core_box.x - grow, core_box.y - grow, core_box.width + 2 * grow,
               core_box.height + 2 * grow) &
      cv::Rect(0, 0, window.width, window.height);
  cv::Mat blob_labels(window.size(), CV_32S, cv::Scalar(0));
  Blob b;
  cv::Rect box;
  // Label 1 is the light; 2 the other cores and keyed pixels, so that the
  // local background's ring (blob_photometry.h) does not take a rim beside
  // the light for background.
  for (int r = 0; r < window.height; ++r) {
    const int* label = labels.ptr<int>(r);
    const std::uint8_t* halo = keyed.ptr<std::uint8_t>(r);
    int* out = blob_labels.ptr<int>(r);
    for (int c = 0; c < window.width; ++c) {
      const bool in_halo = halo[c] != 0 && halo_box.contains(cv::Point(c, r));
      if (label[c] != best && !in_halo) {
        if (label[c] != 0 || halo[c] != 0) out[c] = 2;
        continue;
      }
      out[c] = 1;
      box = b.area_px == 0 ? cv::Rect(c, r, 1, 1) : box | cv::Rect(c, r, 1, 1);
      ++b.area_px;
    }
  }
  b.bbox = box;
  b.fill = static_cast<double>(b.area_px) / std::max(1, box.area());

  internal::BandCrop crop;
  crop.rect = window;
  crop.channel = weakest;
  crop.excess = excess;
  crop.planes = planes;
  crop.labels = &blob_labels;
  crop.offset = roi.tl() + window.tl();
  internal::PhotometryContext context;
  context.colour = true;
  context.colour_keyed = true;
  context.full_scale = full_scale;
  context.background_median = detection.background.median;
  context.sigma_n = detection.background.sigma;
  context.excess_noise = detection.excess_noise;
  context.light_read_noise = detection.light_read_noise;
  context.weakest_read_noise = detection.weakest_read_noise;
  context.min_peak_excess = key.min_peak_excess;
  context.centroid_sigma_floor_px = o.centroid_sigma_floor_px;
  context.shot_noise = o.shot_noise;
  context.max_elongation = o.max_elongation;
  context.live = live;
  // No halo strongly coloured anywhere near: a white patch, not a light.
  if (internal::MeasureBlob(crop, 1, context, &b).rejected) return std::nullopt;
  b.bbox += crop.offset;
  b.found_at_prediction = true;
  if (best_cut) {
    // As the detector marks a cut light (blob_photometry.cpp): its centroid
    // is that of the part in view, its sigma a quarter of its radius.
    b.border_cut = true;
    b.centroid_sigma_px =
        std::max(b.centroid_sigma_px, 0.25 * std::sqrt(b.area_px / M_PI));
  }
  return b;
}

}  // namespace dockbench::lights

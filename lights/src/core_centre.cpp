#include "core_centre.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "components.h"
#include "gaussian_window.h"
#include "median.h"

namespace dockbench::lights::internal {
namespace {

// 20 % of the brightest, as the keyed centroid has weighed since the colour
// key: the halo's far side on a bright rim lifts the weakest channel, not to
// the core's level.
constexpr double kCoreLevel = 0.8;
// The window's radius in inscribed radii. Measured on the pool footage's
// independent labels (tests/data/pool_core_labels.csv, frames 03, 12, 22,
// 30 of each clip; 08, 18, 27 held out): 1.0 leaves the core's own rim out
// of a round light, 1.5 and more reach into a bracket's lobe.
constexpr double kWindowRadii = 1.25;
// The windowed centre (WindowedCentre): its Gaussian's sigma in inscribed
// radii (at least a pixel), and where its weights start, this share of the
// way from the water up to the level at the core's edge. Chosen on the
// footage's independent labels and the layout fit's residual (docs/lights.md,
// "The core's flanks"): a wider window or a base nearer the water reaches
// the halo, which a real LED's lens and the funnel's reflections make
// lopsided.
constexpr double kWindowSigmaRadii = 0.7;
constexpr double kFlankBaseShare = 0.75;
// The windowed centre is taken where nothing touches the core: not merged,
// and the core's centre within this of the blob's bright pixels' centroid
// (a structure pulls that centroid; its pixels would weigh in the window).
constexpr double kWindowedMaxPullPx = 2.0;

// The blob's own pixels, and the unkeyed ones inside its convex hull.
cv::Mat Candidates(const cv::Mat& labels, int k, const cv::Rect& region,
                   const cv::Rect& box) {
  // Each row's first and last pixel of the blob: their hull is the blob's
  // (sorting every pixel for it cost as much as the rest of the detection).
  std::vector<cv::Point> own;
  for (int r = box.y; r < box.y + box.height; ++r) {
    const int* label = labels.ptr<int>(r);
    int first = -1, last = -1;
    for (int c = box.x; c < box.x + box.width; ++c)
      if (label[c] == k) {
        if (first < 0) first = c;
        last = c;
      }
    if (first < 0) continue;
    own.emplace_back(first - region.x, r - region.y);
    if (last != first) own.emplace_back(last - region.x, r - region.y);
  }
  cv::Mat hull_mask(region.size(), CV_8U, cv::Scalar(0));
  if (!own.empty()) {
    std::vector<cv::Point> hull;
    cv::convexHull(own, hull);
    cv::fillConvexPoly(hull_mask, hull, cv::Scalar(255));
  }
  cv::Mat candidates(region.size(), CV_8U, cv::Scalar(0));
  for (int r = 0; r < region.height; ++r) {
    const int* label = labels.ptr<int>(r + region.y) + region.x;
    const auto* in_hull = hull_mask.ptr<std::uint8_t>(r);
    auto* out = candidates.ptr<std::uint8_t>(r);
    for (int c = 0; c < region.width; ++c)
      out[c] = label[c] == k || (label[c] == 0 && in_hull[c]) ? 255 : 0;
  }
  return candidates;
}

// The connected part of core with the most light above level (value's
// sum over it; region pixels), and its bounding box. Not the part nearest
// the blob's centroid: a structure pulls that centroid, and the part
// nearest it can be the sliver of the structure that the halo's hull
// reaches over (the pool footage's frame 6722: the rim, 16 px from the
// LED's core). Nor the largest: where the edge cuts a light, a rope lit
// beside it covers more pixels than the core's visible rim, but not at the
// clipped level of an LED's plateau.
cv::Mat BrightestPart(const cv::Mat& core, const cv::Mat& value, double level,
                      cv::Rect* box) {
  cv::Mat parts, stats, centroids;
  const int n = LabelComponents(core, &parts, &stats, &centroids);
  if (n < 2) return cv::Mat();
  std::vector<double> light(n, 0.0);
  for (int r = 0; r < parts.rows; ++r) {
    const int* part = parts.ptr<int>(r);
    const double* v = value.ptr<double>(r);
    for (int c = 0; c < parts.cols; ++c)
      if (part[c]) light[part[c]] += v[c] - level;
  }
  int chosen = 1;
  for (int i = 2; i < n; ++i)
    if (light[i] > light[chosen]) chosen = i;
  const int* s = stats.ptr<int>(chosen);
  *box = cv::Rect(s[cv::CC_STAT_LEFT], s[cv::CC_STAT_TOP], s[cv::CC_STAT_WIDTH],
                  s[cv::CC_STAT_HEIGHT]);
  return parts == chosen;
}

// The median of the pixels just outside the part (its one-pixel ring inside
// the candidates): the level at the core's edge; background where it has
// none.
double EdgeLevel(const cv::Mat& value, const cv::Mat& part, const cv::Mat& candidates,
                 double background) {
  cv::Mat ring;
  cv::dilate(part, ring, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, 0);
  ring = ring & ~part & candidates;
  std::vector<double> levels;
  for (int r = 0; r < ring.rows; ++r) {
    const auto* in = ring.ptr<std::uint8_t>(r);
    const double* v = value.ptr<double>(r);
    for (int c = 0; c < ring.cols; ++c)
      if (in[c]) levels.push_back(v[c]);
  }
  return levels.empty() ? background : UpperMedian(&levels);
}

// A Gaussian-windowed centroid (SettleWindow), each pixel of mask weighed
// by how far it lies above base. The 0.8-of-peak core the mean shift uses
// is a few pixels for a far or small light, and its thresholded edge moves
// with where the light falls on the pixel grid; the flanks below it are
// smooth. Region pixels.
Eigen::Vector2d WindowedCentre(const cv::Mat& value, const cv::Mat& mask, double base,
                               double sigma_px, const Eigen::Vector2d& centre) {
  return SettleWindow(value.rows, value.cols, sigma_px, centre,
                      [&](int r, int c) {
                        const double v = value.ptr<double>(r)[c];
                        return mask.ptr<std::uint8_t>(r)[c] && v > base ? v - base : 0.0;
                      })
      .centre_px;
}

}  // namespace

CoreCentreResult CoreCentre(const cv::Mat& channel, const cv::Mat& labels, int k,
                            const cv::Rect& box, const Eigen::Vector2d& centroid,
                            double background, double min_core_level) {
  CoreCentreResult out;
  out.centre_px = centroid;
  const int margin = 3;
  const cv::Rect region = cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin,
                                   box.height + 2 * margin) &
                          cv::Rect(0, 0, channel.cols, channel.rows);
  cv::Mat value;
  channel(region).convertTo(value, CV_64F);
  const cv::Mat candidates = Candidates(labels, k, region, box);
  double top = 0.0;
  cv::minMaxLoc(value, nullptr, &top, nullptr, nullptr, candidates);
  if (top < min_core_level) return out;
  const double level = kCoreLevel * top;
  const cv::Mat bright = value > level;
  cv::Mat core = bright & candidates;
  const Eigen::Vector2d origin(region.x, region.y);
  cv::Rect part_box;
  const cv::Mat whole_part = BrightestPart(core, value, level, &part_box);
  if (whole_part.empty()) return out;
  // Everything below reads the part and what touches it (two pixels out, the
  // dilations'), so it runs on the part's box grown by two, clipped to the
  // region: a core is often a fraction of its halo's blob (an 80 px blob
  // near the camera), and the results are the region's exactly (outside the
  // window every pixel is off the part; a side clipped is the image's edge
  // as the region's is).
  const cv::Rect window =
      cv::Rect(part_box.x - 2, part_box.y - 2, part_box.width + 4, part_box.height + 4) &
      cv::Rect(0, 0, region.width, region.height);
  const cv::Mat part = whole_part(window);
  cv::Mat distance;
  cv::distanceTransform(part, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  double inscribed = 0.0;
  cv::minMaxLoc(distance, nullptr, &inscribed);
  // The transform measures to the nearest zero pixel; a part that fills its
  // whole window (a core filling a frame of a few pixels) has none, and its
  // distances are the transform's infinity (a window sized from them asked
  // for petabytes: fuzz_detector). Its window's edges bound it instead.
  if (cv::countNonZero(part) == static_cast<int>(part.total()))
    inscribed = 0.5 * std::min(part.cols, part.rows);
  // Bright pixels outside the candidates (outside the hull, or another
  // blob's) touching the part: the core merges with a structure.
  cv::Mat grown, eroded;
  cv::dilate(part, grown, cv::Mat());
  cv::erode(part, eroded, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, 0);
  const cv::Mat touching = grown & bright(window) & ~candidates(window);
  if (cv::countNonZero(touching) > 0) {
    // The part's outline pixels next to the structure, over all of them.
    cv::Mat near_structure;
    cv::dilate(touching, near_structure, cv::Mat());
    const cv::Mat outline = part & ~eroded;
    out.merged_fraction =
        static_cast<double>(cv::countNonZero(outline & near_structure)) /
        std::max(1, cv::countNonZero(outline));
  }
  const double radius = std::max(1.5, kWindowRadii * inscribed);
  // From the part's own centroid: a lobe pulls it off the core's centre,
  // and the window walks back; a core drawn out along the motion (a flat
  // ridge of deepest points) keeps its middle.
  // In region pixels: the window's offset added to the integer sums keeps
  // them exact.
  const cv::Moments moments = cv::moments(part, true);
  Eigen::Vector2d centre((moments.m10 + window.x * moments.m00) / moments.m00,
                         (moments.m01 + window.y * moments.m00) / moments.m00);
  for (int iteration = 0; iteration < 30; ++iteration) {
    double w_sum = 0.0, wu = 0.0, wv = 0.0;
    const int r0 = std::max(window.y, static_cast<int>(std::floor(centre.y() - radius)));
    const int r1 = std::min(window.y + window.height - 1,
                            static_cast<int>(std::ceil(centre.y() + radius)));
    const int c0 = std::max(window.x, static_cast<int>(std::floor(centre.x() - radius)));
    const int c1 = std::min(window.x + window.width - 1,
                            static_cast<int>(std::ceil(centre.x() + radius)));
    for (int r = r0; r <= r1; ++r) {
      const auto* in = whole_part.ptr<std::uint8_t>(r);
      const double* v = value.ptr<double>(r);
      const double dv = r - centre.y();
      for (int c = c0; c <= c1; ++c) {
        const double du = c - centre.x();
        if (!in[c] || du * du + dv * dv > radius * radius) continue;
        const double w = v[c] - level;
        w_sum += w;
        wu += w * c;
        wv += w * r;
      }
    }
    if (!(w_sum > 0.0)) break;
    const Eigen::Vector2d next(wu / w_sum, wv / w_sum);
    const bool settled = (next - centre).norm() < 0.01;
    centre = next;
    if (settled) break;
  }
  // What structure pulled the bright pixels' centroid by: from the core's
  // own mean, before the window below moves it over the flanks.
  out.pull_px = (centre + origin - centroid).norm();
  if (out.merged_fraction == 0.0 && out.pull_px < kWindowedMaxPullPx) {
    // The core and its flanks, not what lies beyond them in the hull.
    const double sigma = std::max(1.0, kWindowSigmaRadii * inscribed);
    const int grow = static_cast<int>(std::ceil(2.0 * sigma));
    // On the part's box grown by the flanks' reach and a pixel: nothing of
    // the flanks lies outside it.
    const cv::Rect roi =
        cv::Rect(part_box.x - grow - 1, part_box.y - grow - 1,
                 part_box.width + 2 * grow + 2, part_box.height + 2 * grow + 2) &
        cv::Rect(0, 0, region.width, region.height);
    const cv::Mat part_roi = whole_part(roi), candidates_roi = candidates(roi);
    cv::Mat flanks;
    cv::dilate(part_roi, flanks,
               cv::getStructuringElement(cv::MORPH_ELLIPSE,
                                         cv::Size(2 * grow + 1, 2 * grow + 1)),
               cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, 0);
    flanks &= candidates_roi;
    const cv::Mat value_roi = value(roi);
    const double edge = EdgeLevel(value_roi, part_roi, candidates_roi, background);
    const double base = kFlankBaseShare * edge + (1.0 - kFlankBaseShare) * background;
    const Eigen::Vector2d corner(roi.x, roi.y);
    const Eigen::Vector2d windowed =
        WindowedCentre(value_roi, flanks, base, sigma, centre - corner) + corner;
    // A window that walked off the core (flanks it cannot balance) is not
    // a refinement of it.
    if ((windowed - centre).norm() <= sigma) centre = windowed;
  }
  out.centre_px = centre + origin;
  return out;
}

}  // namespace dockbench::lights::internal

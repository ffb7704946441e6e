#include "core_centre.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "components.h"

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

// The connected part of core nearest the centroid (region pixels), and its
// bounding box.
cv::Mat NearestPart(const cv::Mat& core, const Eigen::Vector2d& centroid, cv::Rect* box) {
  cv::Mat parts, stats, centroids;
  if (LabelComponents(core, &parts, &stats, &centroids) < 2) return cv::Mat();
  int chosen = 0;
  double nearest = HUGE_VAL;
  for (int r = 0; r < parts.rows; ++r) {
    const int* part = parts.ptr<int>(r);
    for (int c = 0; c < parts.cols; ++c) {
      if (!part[c]) continue;
      const double d = (Eigen::Vector2d(c, r) - centroid).squaredNorm();
      if (d < nearest) {
        nearest = d;
        chosen = part[c];
      }
    }
  }
  const int* s = stats.ptr<int>(chosen);
  *box = cv::Rect(s[cv::CC_STAT_LEFT], s[cv::CC_STAT_TOP], s[cv::CC_STAT_WIDTH],
                  s[cv::CC_STAT_HEIGHT]);
  return parts == chosen;
}

}  // namespace

CoreCentreResult CoreCentre(const cv::Mat& channel, const cv::Mat& labels, int k,
                            const cv::Rect& box, const Eigen::Vector2d& centroid,
                            double min_core_level) {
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
  const cv::Mat whole_part = NearestPart(core, centroid - origin, &part_box);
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
  out.centre_px = centre + origin;
  out.pull_px = (out.centre_px - centroid).norm();
  return out;
}

}  // namespace dockbench::lights::internal

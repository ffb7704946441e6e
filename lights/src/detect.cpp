#include "dockbench/lights/detect.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <opencv2/imgproc.hpp>

namespace dockbench::lights {
namespace {

double PixelValue(const cv::Mat& m, int r, int c) {
  return m.depth() == CV_8U ? m.at<std::uint8_t>(r, c) : m.at<std::uint16_t>(r, c);
}

double Median(std::vector<double>* v) {
  if (v->empty()) return 0.0;
  auto mid = v->begin() + static_cast<std::ptrdiff_t>(v->size() / 2);
  std::nth_element(v->begin(), mid, v->end());
  return *mid;
}

// Background level of `plane` just outside `box`: the median of the
// perimeter of the box grown by `margin`, skipping other blobs' pixels.
double LocalBackground(const cv::Mat& plane, const cv::Mat& labels, const cv::Rect& box,
                       int margin, double fallback) {
  const cv::Rect grown(box.x - margin, box.y - margin, box.width + 2 * margin,
                       box.height + 2 * margin);
  std::vector<double> values;
  auto take = [&](int r, int c) {
    if (r < 0 || c < 0 || r >= plane.rows || c >= plane.cols) return;
    if (labels.at<int>(r, c) != 0) return;
    values.push_back(PixelValue(plane, r, c));
  };
  for (int c = grown.x; c < grown.x + grown.width; ++c) {
    take(grown.y, c);
    take(grown.y + grown.height - 1, c);
  }
  for (int r = grown.y + 1; r < grown.y + grown.height - 1; ++r) {
    take(r, grown.x);
    take(r, grown.x + grown.width - 1);
  }
  return values.size() >= 4 ? Median(&values) : fallback;
}

Blob MergeBlobs(const std::vector<Blob>& parts) {
  Blob m = parts.front();
  double flux = 0.0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  Eigen::Vector3d colour = Eigen::Vector3d::Zero();
  double var = 0.0;
  m.area_px = 0;
  m.peak = 0.0;
  m.saturated = false;
  for (const auto& p : parts) {
    const double f = std::max(p.flux, 1e-9);
    flux += f;
    centroid += f * p.centroid_px;
    colour += p.colour_bgr * p.area_px;
    var += f * f * p.centroid_sigma_px * p.centroid_sigma_px;
    m.area_px += p.area_px;
    m.peak = std::max(m.peak, p.peak);
    m.saturated = m.saturated || p.saturated;
    m.bbox |= p.bbox;
    m.elongation = std::max(m.elongation, p.elongation);
    m.border_cut = m.border_cut || p.border_cut;
  }
  m.flux = flux;
  m.centroid_px = centroid / flux;
  m.colour_bgr = colour / std::max(1, m.area_px);
  m.centroid_sigma_px = std::sqrt(var) / flux;
  m.fragments = static_cast<int>(parts.size());
  return m;
}

std::vector<Blob> MergeByDistance(const std::vector<Blob>& blobs, double factor) {
  std::vector<int> parent(blobs.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> find = [&](int i) {
    return parent[i] == i ? i : parent[i] = find(parent[i]);
  };
  for (std::size_t i = 0; i < blobs.size(); ++i)
    for (std::size_t j = i + 1; j < blobs.size(); ++j) {
      const double ri = std::sqrt(blobs[i].area_px / M_PI),
                   rj = std::sqrt(blobs[j].area_px / M_PI);
      if ((blobs[i].centroid_px - blobs[j].centroid_px).norm() < factor * (ri + rj))
        parent[find(static_cast<int>(i))] = find(static_cast<int>(j));
    }
  std::vector<std::vector<Blob>> groups(blobs.size());
  for (std::size_t i = 0; i < blobs.size(); ++i)
    groups[find(static_cast<int>(i))].push_back(blobs[i]);
  std::vector<Blob> out;
  for (auto& g : groups)
    if (!g.empty()) out.push_back(g.size() == 1 ? g.front() : MergeBlobs(g));
  return out;
}

std::vector<Blob> MergeByKMeans(const std::vector<Blob>& blobs, int k) {
  if (k <= 0 || static_cast<int>(blobs.size()) <= k) return blobs;
  cv::Mat points(static_cast<int>(blobs.size()), 2, CV_32F);
  for (int i = 0; i < points.rows; ++i) {
    points.at<float>(i, 0) = static_cast<float>(blobs[i].centroid_px.x());
    points.at<float>(i, 1) = static_cast<float>(blobs[i].centroid_px.y());
  }
  // k-means++ seeding draws from cv::theRNG(): fix its state so the same
  // frame always gives the same clusters.
  cv::theRNG().state = 0x6b6d65616e73ULL;
  cv::Mat labels;
  cv::kmeans(points, k, labels,
             cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-3),
             5, cv::KMEANS_PP_CENTERS);
  std::vector<std::vector<Blob>> groups(k);
  for (int i = 0; i < points.rows; ++i) groups[labels.at<int>(i)].push_back(blobs[i]);
  std::vector<Blob> out;
  for (auto& g : groups)
    if (!g.empty()) out.push_back(g.size() == 1 ? g.front() : MergeBlobs(g));
  return out;
}

int ColourIndex(const std::string& colour) {
  return colour == "blue" ? 0 : colour == "green" ? 1 : colour == "red" ? 2 : -1;
}

// Foreground of a colour key (ColourKeyOptions) into ws->mask, holes filled
// where the light's channel is bright; ws->weakest is the weaker of the two
// channels other than the light's.
void ColourKeyMask(const std::vector<cv::Mat>& planes, const ColourKeyOptions& key,
                   double full_scale, DetectorWorkspace* ws) {
  const int light = ColourIndex(key.colour);
  cv::min(planes[(light + 1) % 3], planes[(light + 2) % 3], ws->weakest);
  cv::subtract(planes[light], ws->weakest, ws->excess);  // saturates at 0
  cv::compare(planes[light], key.min_level * full_scale, ws->bright, cv::CMP_GE);
  cv::compare(ws->excess, key.min_excess * full_scale, ws->mask, cv::CMP_GE);
  cv::bitwise_and(ws->mask, ws->bright, ws->mask);
  cv::findContours(ws->mask, ws->outlines, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  ws->filled.create(ws->mask.size(), CV_8U);
  ws->filled.setTo(cv::Scalar(0));
  cv::drawContours(ws->filled, ws->outlines, -1, cv::Scalar(255), cv::FILLED);
  cv::bitwise_and(ws->filled, ws->bright, ws->filled);
  cv::bitwise_or(ws->mask, ws->filled, ws->mask);
}

// A component's pixels, unweighted: its outline, for the shape test of a
// border-cut blob (a light cut by the edge may show only halo, no core).
struct Outline {
  double count = 0.0, u = 0.0, v = 0.0, uu = 0.0, vv = 0.0;
  void Add(int c, int r) {
    count += 1.0;
    u += c;
    v += r;
    uu += static_cast<double>(c) * c;
    vv += static_cast<double>(r) * r;
  }
};

// The edges of the live region a blob touches, and the edge lines (half a
// pixel outside the last live column, row) it would be mirrored across.
struct CutEdges {
  bool left = false, top = false, right = false, bottom = false;
  double u = 0.0, v = 0.0;
  bool across_u() const { return left || right; }
  bool across_v() const { return top || bottom; }
};

// A light cut by an edge may show only a cap of its halo: elongated along
// the edge, and small beside whole lights. Mirrored across the edge a cap
// makes a lens wider along the edge than across it, or a disc; a disc of
// radius r whose centre lies d inside the edge makes a shape about
// (r + d) / r long across it. A blob whose mirrored outline is within 1.5
// across (centres beyond the edge to r / 2 inside it: a disc shown more than
// that is round enough on its own) and max_elongation along is taken as a
// cut disc. A sliver of rim running into the edge mirrors into a longer
// sliver across it and is not. The union is centred on the edge, so it has
// no cross moment and its moment across the edge is the blob's about the
// edge line.
bool IsCutDisc(const Outline& o, const CutEdges& e, double max_elongation) {
  const double mean_u = o.u / o.count, mean_v = o.v / o.count;
  const double muu = o.uu / o.count - mean_u * mean_u + 1.0 / 12.0 +
                     (e.across_u() ? (mean_u - e.u) * (mean_u - e.u) : 0.0);
  const double mvv = o.vv / o.count - mean_v * mean_v + 1.0 / 12.0 +
                     (e.across_v() ? (mean_v - e.v) * (mean_v - e.v) : 0.0);
  // Along the edge: v for a left or right edge, u for a top or bottom one;
  // in a corner either.
  const bool corner = e.across_u() && e.across_v();
  const double along = corner ? std::max(muu, mvv) : e.across_u() ? mvv : muu;
  const double across = corner ? std::min(muu, mvv) : e.across_u() ? muu : mvv;
  return std::sqrt(across / along) <= 1.5 && std::sqrt(along / across) <= max_elongation;
}

// A light whose halo lies on a bright structure (the funnel's rim) keeps
// only the halo's far side under the key: a U open towards the structure,
// too elongated to pass for a light, whose white core is no hole to fill.
// The core is where every channel is near full scale (level); a patch of
// such pixels, outside the key, that lies wholly inside the convex hull of
// the U is that light's core and joins component k. The structure the halo
// lies on runs out of the hull and stays out. Planes and labels are the
// band's crop; returns whether anything was added (b's area, box and fill
// then include it).
bool CompleteOpenCore(int k, double level, const cv::Mat& weakest, const cv::Mat& bright,
                      const cv::Mat& keyed, cv::Mat* labels, Blob* b,
                      DetectorWorkspace* ws) {
  // One pixel beyond the hull's box: a patch that reaches it is not inside.
  const cv::Rect near =
      cv::Rect(b->bbox.x - 1, b->bbox.y - 1, b->bbox.width + 2, b->bbox.height + 2) &
      cv::Rect(0, 0, labels->cols, labels->rows);
  cv::compare(weakest(near), level, ws->core, cv::CMP_GE);
  cv::bitwise_and(ws->core, bright(near), ws->core);
  cv::bitwise_and(ws->core, ~keyed(near), ws->core);
  // Most blobs rejected as elongated are rim slivers with no core beside
  // them: their hull is not worth computing.
  if (cv::countNonZero(ws->core) == 0) return false;
  ws->points.clear();
  for (int r = b->bbox.y; r < b->bbox.y + b->bbox.height; ++r)
    for (int c = b->bbox.x; c < b->bbox.x + b->bbox.width; ++c)
      if (labels->at<int>(r, c) == k) ws->points.emplace_back(c, r);
  cv::convexHull(ws->points, ws->hull);
  ws->inside.create(near.size(), CV_8U);
  ws->inside.setTo(cv::Scalar(0));
  for (auto& q : ws->hull) q -= near.tl();
  cv::fillConvexPoly(ws->inside, ws->hull, cv::Scalar(255));
  const int n = cv::connectedComponents(ws->core, ws->core_labels, 8, CV_32S);
  std::vector<bool> out_of_hull(n, false);
  for (int r = 0; r < near.height; ++r)
    for (int c = 0; c < near.width; ++c) {
      const int label = ws->core_labels.at<int>(r, c);
      if (label > 0 && ws->inside.at<std::uint8_t>(r, c) == 0) out_of_hull[label] = true;
    }
  int added = 0;
  cv::Rect box = b->bbox;
  for (int r = 0; r < near.height; ++r)
    for (int c = 0; c < near.width; ++c) {
      const int label = ws->core_labels.at<int>(r, c);
      if (label == 0 || out_of_hull[label]) continue;
      labels->at<int>(r + near.y, c + near.x) = k;
      box |= cv::Rect(c + near.x, r + near.y, 1, 1);
      ++added;
    }
  if (added == 0) return false;
  b->area_px += added;
  b->bbox = box;
  b->fill = static_cast<double>(b->area_px) / std::max(1, box.area());
  return true;
}

// The part of `region` inside its dead edge bands (see DetectLights).
cv::Rect LiveRegion(const cv::Mat& region, double dead_level) {
  auto dead = [&](const cv::Mat& line) {
    double max_value = 0.0;
    cv::minMaxLoc(line.reshape(1), nullptr, &max_value);
    return max_value < dead_level;
  };
  int left = 0, right = region.cols, top = 0, bottom = region.rows;
  // At most a quarter of the region from each side: a dark frame is not a border.
  while (left < region.cols / 4 && dead(region.col(left))) ++left;
  while (right > region.cols - region.cols / 4 && dead(region.col(right - 1))) --right;
  while (top < region.rows / 4 && dead(region.row(top))) ++top;
  while (bottom > region.rows - region.rows / 4 && dead(region.row(bottom - 1))) --bottom;
  return cv::Rect(left, top, right - left, bottom - top);
}

}  // namespace

bool ColourKeyOptions::Validate(std::string* error) const {
  if (!colour.empty() && ColourIndex(colour) < 0) {
    if (error)
      *error = "colour key: unknown colour '" + colour +
               "' (blue, green, red, or empty for off)";
    return false;
  }
  if (!(min_area_fraction >= 0.0 && min_area_fraction <= 1.0)) {
    if (error) *error = "colour key: min_area_fraction must be in [0, 1]";
    return false;
  }
  if (!(min_level > 0.0 && min_level <= 1.0) ||
      !(min_excess > 0.0 && min_excess <= 1.0)) {
    if (error)
      *error =
          "colour key: min_level and min_excess must be in (0, 1] (fractions of full "
          "scale)";
    return false;
  }
  if (!(min_peak_excess >= 0.0 && min_peak_excess <= 1.0)) {
    if (error)
      *error = "colour key: min_peak_excess must be in [0, 1] (a fraction of full scale)";
    return false;
  }
  return true;
}

const char* DetectionStatusName(DetectionStatus s) {
  switch (s) {
    case DetectionStatus::kOk:
      return "ok";
    case DetectionStatus::kInvalidOptions:
      return "invalid_options";
    case DetectionStatus::kInvalidImage:
      return "invalid_image";
    case DetectionStatus::kInvalidRoi:
      return "invalid_roi";
    case DetectionStatus::kNoLights:
      return "no_lights";
    case DetectionStatus::kSaturated:
      return "saturated";
  }
  return "unknown";
}

bool DetectorOptions::Validate(std::string* error) const {
  if (!channel.Validate(error) || !threshold.Validate(error) ||
      !colour_key.Validate(error))
    return false;
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (min_area_px < 1 || max_area_px < 0 ||
      (max_area_px > 0 && max_area_px < min_area_px))
    return fail("blob area limits: need 1 <= min_area_px <= max_area_px (0: automatic)");
  if (!(max_elongation >= 1.0) || !(min_fill >= 0.0 && min_fill <= 1.0))
    return fail("blob shape limits: max_elongation >= 1, min_fill in [0, 1]");
  if (!(merge_factor >= 0.0 && merge_factor < 100.0))
    return fail("merge_factor: must be in [0, 100)");
  if (merge == MergeMethod::kKMeans && expected_lights < 1)
    return fail("k-means merging needs expected_lights >= 1");
  if (!(centroid_sigma_floor_px >= 0.0 && centroid_sigma_floor_px < 100.0))
    return fail("centroid_sigma_floor_px: must be in [0, 100)");
  if (roi.width < 0 || roi.height < 0) return fail("roi: negative size");
  return true;
}

LightDetection DetectLights(const cv::Mat& image, const DetectorOptions& o) {
  DetectorWorkspace workspace;
  return DetectLights(image, o, &workspace);
}

LightDetection DetectLights(const cv::Mat& image, const DetectorOptions& o,
                            DetectorWorkspace* ws) {
  LightDetection d;
  auto fail = [&](DetectionStatus status, const std::string& what) {
    d.status = status;
    d.message = what;
    return d;
  };
  std::string why;
  if (!o.Validate(&why)) return fail(DetectionStatus::kInvalidOptions, why);
  if (image.empty()) return fail(DetectionStatus::kInvalidImage, "empty image");
  if (image.depth() != CV_8U && image.depth() != CV_16U)
    return fail(DetectionStatus::kInvalidImage,
                "unsupported pixel depth (8-bit or 16-bit unsigned expected)");
  cv::Mat bgr = image;
  if (image.channels() == 4) {
    cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
  } else if (image.channels() != 1 && image.channels() != 3) {
    return fail(
        DetectionStatus::kInvalidImage,
        "unsupported channel count " + std::to_string(image.channels()) + " (1, 3 or 4)");
  }
  d.colour = bgr.channels() == 3;
  const cv::Rect full(0, 0, bgr.cols, bgr.rows);
  const cv::Rect roi = o.roi.area() > 0 ? o.roi : full;
  if ((roi & full) != roi)
    return fail(DetectionStatus::kInvalidRoi,
                "region of interest " + std::to_string(roi.width) + "x" +
                    std::to_string(roi.height) + "+" + std::to_string(roi.x) + "+" +
                    std::to_string(roi.y) + " is not inside the " +
                    std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) + " image");
  const cv::Mat region = bgr(roi);
  std::vector<cv::Mat>& all_planes = ws->planes;
  if (d.colour) {
    cv::split(region, all_planes);
  } else {
    all_planes.clear();
  }
  d.colour_keyed = d.colour && o.colour_key.enabled();
  // A keyed light is weighed in the weakest other channel: it rises only in
  // the core, where the light saturates every channel, while the light's own
  // channel is saturated over the whole halo, whose extent depends on what is
  // behind it (a halo over a bright structure reaches further).
  const double full_scale =
      region.depth() == CV_8U ? 255.0 : 65535.0;  // the channel's depth too
  if (d.colour_keyed) ColourKeyMask(all_planes, o.colour_key, full_scale, ws);
  const cv::Mat channel =
      d.colour_keyed ? ws->weakest
                     : SelectChannel(region, o.channel, d.colour ? &all_planes : nullptr);
  // Dead bands along the edges (analogue video's black border: the pool
  // footage has 11 black columns on the left): a light reaching one is cut
  // as at the image's edge. A band is columns (rows) from the edge whose
  // brightest pixel stays under 2 % of full scale in every channel.
  const cv::Rect live = LiveRegion(region, 0.02 * full_scale);
  d.background = EstimateBackground(channel);
  if (d.background.median >= 0.9 * full_scale)
    return fail(DetectionStatus::kSaturated,
                "the region is saturated (background median " +
                    std::to_string(d.background.median) + " of " +
                    std::to_string(full_scale) + ")");

  if (!d.colour_keyed)
    BradleyRothThreshold(channel, o.threshold, d.background, &ws->mask, &ws->integral,
                         &ws->above, &ws->floor);
  const cv::Mat& mask = ws->mask;
  // Connected components on the bands of rows that hold foreground, not on
  // the whole frame: labelling a 1280 x 960 mask costs several ms on one
  // core, the few crops around the lights a fraction of that. Bands closer
  // than twice the margin are joined so no component is split or seen twice.
  const int margin = 6;
  std::vector<std::pair<int, int>> bands;
  for (int r = 0; r < mask.rows; ++r) {
    if (cv::countNonZero(mask.row(r)) == 0) continue;
    if (!bands.empty() && r - bands.back().second <= 2 * margin)
      bands.back().second = r;
    else
      bands.push_back({r, r});
  }
  if (bands.empty())
    return fail(DetectionStatus::kNoLights, "no pixel above the threshold");

  const int max_area =
      o.max_area_px > 0 ? o.max_area_px : std::max(o.min_area_px, roi.area() / 20);
  const double sigma_n = d.background.sigma;
  std::vector<Blob> accepted;
  // Per accepted blob, its area for the colour key's area test: a cut
  // disc's with its mirror image (below).
  std::vector<int> completed_area_px;
  for (const auto& [band_r0, band_r1] : bands) {
    const cv::Rect extent = cv::boundingRect(mask.rowRange(band_r0, band_r1 + 1));
    const int band_c0 = extent.x, band_c1 = extent.x + extent.width - 1;
    const cv::Rect crop =
        cv::Rect(band_c0 - margin, band_r0 - margin, band_c1 - band_c0 + 1 + 2 * margin,
                 band_r1 - band_r0 + 1 + 2 * margin) &
        cv::Rect(0, 0, mask.cols, mask.rows);
    const cv::Mat crop_channel = channel(crop);
    const cv::Mat crop_excess = d.colour_keyed ? ws->excess(crop) : cv::Mat();
    std::vector<cv::Mat> planes;
    for (const auto& p : all_planes) planes.push_back(p(crop));
    const cv::Point offset = roi.tl() + crop.tl();
    cv::Mat labels, stats, centroids;
    const int n =
        cv::connectedComponentsWithStats(mask(crop), labels, stats, centroids, 8, CV_32S);
    d.components += n - 1;
    for (int k = 1; k < n; ++k) {
      Blob b;
      b.area_px = stats.at<int>(k, cv::CC_STAT_AREA);
      b.bbox = cv::Rect(
          stats.at<int>(k, cv::CC_STAT_LEFT), stats.at<int>(k, cv::CC_STAT_TOP),
          stats.at<int>(k, cv::CC_STAT_WIDTH), stats.at<int>(k, cv::CC_STAT_HEIGHT));
      b.fill = static_cast<double>(b.area_px) / std::max(1, b.bbox.area());
      // Rejected before its photometry: the component's plain centroid.
      auto reject_unmeasured = [&](const char* reason) {
        b.centroid_px = Eigen::Vector2d(centroids.at<double>(k, 0) + offset.x,
                                        centroids.at<double>(k, 1) + offset.y);
        b.bbox += offset;
        d.rejected.push_back({b, reason});
      };
      if (b.area_px < o.min_area_px || b.area_px > max_area) {
        reject_unmeasured(b.area_px < o.min_area_px ? "too small" : "too large");
        continue;
      }
      double shape_elongation = 1.0;
      int completed_area = 0;
      // The blob's photometry and shape from its pixels in labels; false when
      // it is rejected before it can be measured.
      const auto measure = [&]() -> bool {
        double peak_excess = 0.0;
        b.peak = 0.0;
        for (int r = b.bbox.y; r < b.bbox.y + b.bbox.height; ++r)
          for (int c = b.bbox.x; c < b.bbox.x + b.bbox.width; ++c)
            if (labels.at<int>(r, c) == k) {
              b.peak = std::max(b.peak, PixelValue(crop_channel, r, c));
              if (d.colour_keyed)
                peak_excess = std::max(peak_excess, PixelValue(crop_excess, r, c));
            }
        b.saturated = b.peak >= full_scale;
        if (d.colour_keyed && peak_excess < o.colour_key.min_peak_excess * full_scale) {
          reject_unmeasured("weakly coloured");
          return false;
        }
        double bg = LocalBackground(crop_channel, labels, b.bbox, 3, d.background.median);
        // A keyed blob's core: pixels within 20 % of its peak in the weakest
        // channel. A halo's far side may lie on a bright rim or vane that lifts
        // this channel too, but not to the core's level.
        if (d.colour_keyed) bg = std::max(bg, 0.8 * b.peak);
        // The blob plus its rim: pixels just outside the threshold still carry
        // the light's flux and, left out, bias the centroid towards the brighter side.
        const int m = 2;
        const cv::Rect area = cv::Rect(b.bbox.x - m, b.bbox.y - m, b.bbox.width + 2 * m,
                                       b.bbox.height + 2 * m) &
                              cv::Rect(0, 0, crop.width, crop.height);
        // Both passes below weigh the same pixels: the component's own, and
        // unlabelled rim pixels clearly above the background.
        // A keyed blob is the whole light, core and halo: a rim pixel outside it
        // is other structure (the bright rim a halo touches), not the light.
        auto weighed = [&](int label, double w) {
          return label == k || (!d.colour_keyed && label == 0 && w > 3.0 * sigma_n);
        };
        double w_sum = 0.0, wu = 0.0, wv = 0.0;
        for (int r = area.y; r < area.y + area.height; ++r)
          for (int c = area.x; c < area.x + area.width; ++c) {
            const int label = labels.at<int>(r, c);
            const double value = PixelValue(crop_channel, r, c);
            const double w = value - bg;
            if (!weighed(label, w)) continue;
            if (w <= 0.0) continue;
            w_sum += w;
            wu += w * c;
            wv += w * r;
          }
        if (!(w_sum > 0.0)) {
          d.rejected.push_back({b, "no flux above the local background"});
          return false;
        }
        const double u = wu / w_sum, v = wv / w_sum;
        double suu = 0.0, svv = 0.0, suv = 0.0, spread_u = 0.0, spread_v = 0.0;
        Outline outline;
        Eigen::Vector3d colour = Eigen::Vector3d::Zero();
        for (int r = area.y; r < area.y + area.height; ++r)
          for (int c = area.x; c < area.x + area.width; ++c) {
            const int label = labels.at<int>(r, c);
            const double w = PixelValue(crop_channel, r, c) - bg;
            if (!weighed(label, w)) continue;
            if (w > 0.0) {
              suu += w * (c - u) * (c - u);
              svv += w * (r - v) * (r - v);
              suv += w * (c - u) * (r - v);
            }
            // A keyed blob's centroid uses its core alone: only those pixels' noise
            // counts.
            if (w > 0.0 || !d.colour_keyed) {
              spread_u += (c - u) * (c - u);
              spread_v += (r - v) * (r - v);
            }
            if (label != k) continue;
            outline.Add(c, r);
            if (d.colour)
              for (int ch = 0; ch < 3; ++ch) colour[ch] += PixelValue(planes[ch], r, c);
          }
        if (d.colour) {
          for (int ch = 0; ch < 3; ++ch)
            colour[ch] =
                std::max(0.0, colour[ch] / b.area_px -
                                  LocalBackground(planes[ch], labels, b.bbox, 3, 0.0));
        } else {
          colour.setConstant(b.peak - bg);
        }
        b.colour_bgr = colour;
        b.flux = w_sum;
        b.centroid_px = Eigen::Vector2d(u + offset.x, v + offset.y);
        const double var_u = sigma_n * sigma_n * spread_u / (w_sum * w_sum);
        const double var_v = sigma_n * sigma_n * spread_v / (w_sum * w_sum);
        b.centroid_sigma_px =
            std::max(o.centroid_sigma_floor_px, std::sqrt(0.5 * (var_u + var_v)));
        // Second moments of the weighted blob; a pixel's own extent (1/12) keeps
        // one-pixel-wide blobs finite.
        Eigen::Matrix2d moments;
        moments << suu / w_sum + 1.0 / 12.0, suv / w_sum, suv / w_sum,
            svv / w_sum + 1.0 / 12.0;
        const Eigen::Vector2d ev =
            Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(moments).eigenvalues();
        b.elongation = std::sqrt(ev[1] / std::max(ev[0], 1e-12));
        // Touching the region's edge: the light may continue outside it.
        CutEdges edges;  // in crop coordinates, as the outline's sums
        edges.left = b.bbox.x + crop.x <= live.x;
        edges.top = b.bbox.y + crop.y <= live.y;
        edges.right = b.bbox.x + crop.x + b.bbox.width >= live.x + live.width;
        edges.bottom = b.bbox.y + crop.y + b.bbox.height >= live.y + live.height;
        edges.u = edges.left ? live.x - 0.5 - crop.x : live.x + live.width - 0.5 - crop.x;
        edges.v = edges.top ? live.y - 0.5 - crop.y : live.y + live.height - 0.5 - crop.y;
        b.border_cut = edges.across_u() || edges.across_v();
        shape_elongation = b.elongation;
        completed_area = b.area_px;
        if (b.border_cut) {
          b.centroid_sigma_px =
              std::max(b.centroid_sigma_px, 0.25 * std::sqrt(b.area_px / M_PI));
          // A cut disc passes the shape test, and the colour key's area test
          // counts it with its mirror image.
          if (IsCutDisc(outline, edges, o.max_elongation)) {
            shape_elongation = 1.0;
            completed_area *= (edges.across_u() ? 2 : 1) * (edges.across_v() ? 2 : 1);
          }
        }
        return true;
      };
      if (!measure()) continue;
      if (d.colour_keyed && b.area_px >= 6 && shape_elongation > o.max_elongation &&
          CompleteOpenCore(k, o.colour_key.min_level * full_scale, ws->weakest(crop),
                           ws->bright(crop), mask(crop), &labels, &b, ws) &&
          !measure())
        continue;
      b.bbox += offset;
      // Shape statistics of a handful of pixels say nothing.
      if (b.area_px >= 6 && shape_elongation > o.max_elongation) {
        d.rejected.push_back({b, "elongated"});
      } else if (b.area_px >= 9 && b.fill < o.min_fill) {
        d.rejected.push_back({b, "irregular"});
      } else {
        accepted.push_back(b);
        completed_area_px.push_back(completed_area);
      }
    }
  }
  if (d.colour_keyed) {
    // A keyed light is one filled disc, so there are no fragments to merge;
    // merging by distance joined two bloomed LEDs 36 degrees apart on the
    // pool footage. What is left beside the lights are slivers of rim and
    // vane lit blue by a halo: far smaller than any light of the frame.
    int largest = 0;
    for (const auto& b : accepted) largest = std::max(largest, b.area_px);
    std::vector<Blob> kept;
    for (std::size_t i = 0; i < accepted.size(); ++i) {
      Blob& b = accepted[i];
      if (completed_area_px[i] < o.colour_key.min_area_fraction * largest)
        d.rejected.push_back({b, "too small beside the largest light"});
      else
        kept.push_back(b);
    }
    accepted = std::move(kept);
  } else if (o.merge == MergeMethod::kDistance && o.merge_factor > 0.0) {
    accepted = MergeByDistance(accepted, o.merge_factor);
  } else if (o.merge == MergeMethod::kKMeans) {
    accepted = MergeByKMeans(accepted, o.expected_lights);
  }
  std::sort(accepted.begin(), accepted.end(), [](const Blob& a, const Blob& b) {
    if (a.flux != b.flux) return a.flux > b.flux;
    return a.centroid_px.x() < b.centroid_px.x();
  });
  d.blobs = std::move(accepted);
  return d;
}

}  // namespace dockbench::lights

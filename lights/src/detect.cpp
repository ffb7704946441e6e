#include "dockbench/lights/detect.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "background_map.h"
#include "blob_photometry.h"
#include "components.h"
#include "mask_rows.h"

namespace dockbench::lights {
namespace {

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

// Foreground of a colour key (ColourKeyOptions) into ws->mask, holes filled
// where the light's channel is bright; ws->weakest is the weaker of the two
// channels other than the light's.
void ColourKeyMask(const std::vector<cv::Mat>& planes, const ColourKeyOptions& key,
                   double full_scale, DetectorWorkspace* ws) {
  internal::KeyChannels(planes, key, full_scale, &ws->weakest, &ws->excess, &ws->bright,
                        &ws->mask);
  ws->filled.create(ws->mask.size(), CV_8U);
  ws->filled.setTo(cv::Scalar(0));
  // Outlines only over the rows the key holds: the rows around them are
  // empty, and findContours pads its input with zeros, so they are the same
  // outlines as the whole frame's.
  int r0 = 0, r1 = ws->mask.rows - 1;
  while (r0 <= r1 && !internal::RowHasNonZero(ws->mask, r0)) ++r0;
  while (r1 >= r0 && !internal::RowHasNonZero(ws->mask, r1)) --r1;
  if (r0 > r1) {  // nothing keyed
    ws->outlines.clear();
    return;
  }
  cv::findContours(ws->mask.rowRange(r0, r1 + 1), ws->outlines, cv::RETR_EXTERNAL,
                   cv::CHAIN_APPROX_SIMPLE, cv::Point(0, r0));
  cv::drawContours(ws->filled, ws->outlines, -1, cv::Scalar(255), cv::FILLED);
  cv::bitwise_and(ws->filled, ws->bright, ws->filled);
  cv::bitwise_or(ws->mask, ws->filled, ws->mask);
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

}  // namespace

bool ColourKeyOptions::Validate(std::string* error) const {
  if (!colour.empty() && internal::ColourIndex(colour) < 0) {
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

const char* MergeMethodName(MergeMethod method) {
  switch (method) {
    case MergeMethod::kNone:
      return "none";
    case MergeMethod::kDistance:
      return "distance";
    case MergeMethod::kKMeans:
      return "kmeans";
  }
  return "?";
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
  if (!(shot_noise >= 0.0 && shot_noise <= 1.0))
    return fail("shot_noise: must be in [0, 1] of full scale");
  if (roi.width < 0 || roi.height < 0) return fail("roi: negative size");
  return true;
}

LightDetection DetectLights(const cv::Mat& image, const DetectorOptions& o) {
  DetectorWorkspace workspace;
  return DetectLights(image, o, &workspace);
}

namespace {

// Bands of rows that hold foreground, closer than twice the margin joined,
// so that no component is split or seen twice.
std::vector<std::pair<int, int>> ForegroundBands(const cv::Mat& mask, int margin) {
  std::vector<std::pair<int, int>> bands;
  for (int r = 0; r < mask.rows; ++r) {
    if (!internal::RowHasNonZero(mask, r)) continue;
    if (!bands.empty() && r - bands.back().second <= 2 * margin)
      bands.back().second = r;
    else
      bands.push_back({r, r});
  }
  return bands;
}

// The foreground with each light's halo, for the water's map: a halo
// below the threshold lifts the tiles it reaches, unevenly about the light,
// and the window then reads that lift as the water's slope. Near contact
// in coastal water (2 m, 8 px lights, halos of 10 px sigma) the map's
// slope under a light was 0.006-0.03 counts per px off, which moved
// the window 0.005-0.015 px, light by light (docs/lights.md, "The halos'
// tiles"). The mask opened by a pixel (the threshold's specks of noise
// would cover the frame) and grown by kHaloPx, or'd with the mask. The
// growth runs on the bands of rows that hold what the opening leaves (the
// lights' cores), not on the whole frame the specks spread over.
const cv::Mat& HaloMask(DetectorWorkspace* ws) {
  constexpr int kHaloPx = 8;
  const int reach = kHaloPx + 1;
  const cv::Mat element =
      cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * reach + 1, 2 * reach + 1));
  cv::erode(ws->mask, ws->map_work, cv::Mat());
  ws->mask.copyTo(ws->map_mask);
  const int rows = ws->mask.rows;
  cv::Mat grown;
  // Bands closer than twice the reach are joined: the growths do not overlap.
  for (const auto& [first, last] : ForegroundBands(ws->map_work, reach)) {
    const cv::Range around(std::max(0, first - reach), std::min(rows, last + 1 + reach));
    cv::dilate(ws->map_work.rowRange(around), grown, element);
    cv::Mat out = ws->map_mask.rowRange(around);
    cv::bitwise_or(out, grown, out);
  }
  return ws->map_mask;
}

// What the components of every band share.
struct BandScan {
  const DetectorOptions& o;
  const internal::PhotometryContext& photometry;
  const cv::Mat& channel;
  const std::vector<cv::Mat>& planes;
  cv::Rect roi;
  int margin = 6;
  int max_area = 0;
  double full_scale = 255.0;
};

// One band's components, measured: accepted ones with their area for the
// colour key's area test (a cut disc's with its mirror image), rejected ones
// into the detection with the reason.
void ScanBand(const BandScan& x, std::pair<int, int> rows, DetectorWorkspace* ws,
              LightDetection* d, std::vector<Blob>* accepted,
              std::vector<int>* completed_area_px) {
  const DetectorOptions& o = x.o;
  const cv::Mat& mask = ws->mask;
  const cv::Rect extent = cv::boundingRect(mask.rowRange(rows.first, rows.second + 1));
  const int band_c0 = extent.x, band_c1 = extent.x + extent.width - 1;
  const cv::Rect crop = cv::Rect(band_c0 - x.margin, rows.first - x.margin,
                                 band_c1 - band_c0 + 1 + 2 * x.margin,
                                 rows.second - rows.first + 1 + 2 * x.margin) &
                        cv::Rect(0, 0, mask.cols, mask.rows);
  const cv::Point offset = x.roi.tl() + crop.tl();
  cv::Mat labels, stats, centroids;
  const int n = internal::LabelComponents(mask(crop), &labels, &stats, &centroids);
  internal::BandCrop band;
  band.rect = crop;
  band.channel = x.channel(crop);
  if (d->colour_keyed) band.excess = ws->excess(crop);
  for (const auto& p : x.planes) band.planes.push_back(p(crop));
  band.labels = &labels;
  band.offset = offset;
  d->components += n - 1;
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
      d->rejected.push_back({b, reason});
    };
    if (b.area_px < o.min_area_px || b.area_px > x.max_area) {
      reject_unmeasured(b.area_px < o.min_area_px ? "too small" : "too large");
      continue;
    }
    // Measured again when the core of a U is added (CompleteOpenCore).
    auto measure = [&]() {
      const internal::Photometry p = internal::MeasureBlob(band, k, x.photometry, &b);
      if (p.rejected) reject_unmeasured(p.rejected);
      return p;
    };
    internal::Photometry p = measure();
    if (p.rejected) continue;
    if (d->colour_keyed && b.area_px >= 6 && p.shape_elongation > o.max_elongation &&
        CompleteOpenCore(k, o.colour_key.min_level * x.full_scale, ws->weakest(crop),
                         ws->bright(crop), mask(crop), &labels, &b, ws)) {
      p = measure();
      if (p.rejected) continue;
    }
    b.bbox += offset;
    // Shape statistics of a handful of pixels say nothing.
    if (b.area_px >= 6 && p.shape_elongation > o.max_elongation) {
      d->rejected.push_back({b, "elongated"});
    } else if (b.area_px >= 9 && b.fill < o.min_fill) {
      d->rejected.push_back({b, "irregular"});
    } else {
      if (d->colour_keyed) {
        b.bbox -= offset;
        internal::CentreOnCore(band, k, x.photometry, &b);
        b.bbox += offset;
      }
      accepted->push_back(b);
      completed_area_px->push_back(p.completed_area_px);
    }
  }
}

// The accepted blobs as lights: keyed ones far smaller than the frame's
// largest dropped, others merged by the chosen method; brightest first.
std::vector<Blob> LightsOf(std::vector<Blob> accepted,
                           const std::vector<int>& completed_area_px,
                           const DetectorOptions& o, LightDetection* d) {
  if (d->colour_keyed) {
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
        d->rejected.push_back({b, "too small beside the largest light"});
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
  return accepted;
}

}  // namespace

namespace {
LightDetection DetectOnce(const cv::Mat& image, const DetectorOptions& o,
                          DetectorWorkspace* ws);
}  // namespace

namespace {

// A pose needs this many lights.
constexpr std::size_t kPoseLights = 4;
// A threshold blob within this of a keyed light's centre is that light.
constexpr double kSameLightPx = 2.0;

// Whether the threshold's detection t finds every light the key's d found
// (a blob within kSameLightPx of each) and more lights besides.
bool ThresholdExplainsKey(const LightDetection& d, const LightDetection& t) {
  if (t.status != DetectionStatus::kOk || t.blobs.size() <= d.blobs.size()) return false;
  for (const Blob& keyed : d.blobs) {
    const bool found = std::any_of(t.blobs.begin(), t.blobs.end(), [&](const Blob& b) {
      return (b.centroid_px - keyed.centroid_px).norm() <= kSameLightPx;
    });
    if (!found) return false;
  }
  return true;
}

}  // namespace

LightDetection DetectLights(const cv::Mat& image, const DetectorOptions& o,
                            DetectorWorkspace* ws) {
  LightDetection d = DetectOnce(image, o, ws);
  // No usable light by the key: none found, or only components its tests
  // refused (a render's far LEDs, too small and pale for the key's area
  // test, were 0 usable blobs of 4 components and no pose).
  const bool none_usable = d.status == DetectionStatus::kNoLights ||
                           (d.status == DetectionStatus::kOk && d.blobs.empty());
  if (!d.colour_keyed || !o.colour_key.fall_back_to_threshold) return d;
  DetectorOptions unkeyed = o;
  unkeyed.colour_key.colour.clear();
  if (none_usable) return DetectOnce(image, unkeyed, ws);
  // Some keyed lights, fewer than a pose needs: a pure-colour light whose
  // channel crosses the key's level as it nears is keyed in part (a render's
  // LEDs at 2 m in coastal water: one 5 px fragment where the threshold
  // found six discs of 186 px). The threshold's lights stand instead where
  // they hold a blob on every keyed light's centre and more besides.
  // Only pure-colour lights key in part: a white core (every light of the
  // pool footage) is keyed whole with its halo.
  const double full_scale = image.depth() == CV_8U ? 255.0 : 65535.0;
  const bool pure_colour =
      std::any_of(d.blobs.begin(), d.blobs.end(), [&](const Blob& b) {
        return b.peak - d.background.median < internal::kMinCoreContrast * full_scale;
      });
  if (d.status != DetectionStatus::kOk || d.blobs.size() >= kPoseLights || !pure_colour)
    return d;
  LightDetection t = DetectOnce(image, unkeyed, ws);
  return ThresholdExplainsKey(d, t) ? t : d;
}

namespace {

LightDetection DetectOnce(const cv::Mat& image, const DetectorOptions& o,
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
  const cv::Rect live = internal::LiveRegion(region, 0.02 * full_scale);
  d.live = live + roi.tl();
  d.background = EstimateBackground(channel);
  if (d.background.median >= 0.9 * full_scale)
    return fail(DetectionStatus::kSaturated,
                "the region is saturated (background median " +
                    std::to_string(d.background.median) + " of " +
                    std::to_string(full_scale) + ")");
  if (!d.colour_keyed)
    BradleyRothThreshold(channel, o.threshold, d.background, &ws->mask, &ws->integral,
                         &ws->above, &ws->floor);
  // Connected components on the bands of rows that hold foreground, not on
  // the whole frame: labelling a 1280 x 960 mask costs several ms on one
  // core, the few crops around the lights a fraction of that.
  const int margin = 6;
  const std::vector<std::pair<int, int>> bands = ForegroundBands(ws->mask, margin);
  if (bands.empty())
    return fail(DetectionStatus::kNoLights, "no pixel above the threshold");
  internal::PhotometryContext photometry;
  photometry.colour = d.colour;
  photometry.colour_keyed = d.colour_keyed;
  photometry.full_scale = full_scale;
  photometry.background_median = d.background.median;
  photometry.sigma_n = d.background.sigma;
  // Only an unkeyed blob's windowed centroid weighs by it and reads the map.
  internal::BackgroundMap background_map;
  if (!d.colour_keyed) {
    const PixelNoiseEstimate noise = MeasurePixelNoise(channel);
    photometry.pixel_noise = noise.sigma;
    photometry.pixel_noise_level = noise.level;
    background_map = internal::BackgroundMap(channel, ws->integral, HaloMask(ws),
                                             photometry.pixel_noise);
    if (!background_map.empty()) photometry.background_map = &background_map;
  }
  photometry.shot_noise = o.shot_noise;
  if (const int light_index = internal::ColourIndex(o.colour_key.colour);
      d.colour_keyed && light_index >= 0) {
    const PixelNoiseEstimate light = MeasurePixelNoise(all_planes[light_index]);
    const PixelNoiseEstimate weakest = MeasurePixelNoise(ws->weakest);
    if (light.sigma > 0.0 && weakest.sigma > 0.0) {
      d.excess_noise = std::hypot(light.sigma, weakest.sigma);
      auto read = [&](const PixelNoiseEstimate& e) {
        return std::sqrt(internal::ReadVariance(photometry, e.sigma, e.level));
      };
      d.light_read_noise = read(light);
      d.weakest_read_noise = read(weakest);
    }
  }
  photometry.excess_noise = d.excess_noise;
  photometry.light_read_noise = d.light_read_noise;
  photometry.weakest_read_noise = d.weakest_read_noise;
  photometry.min_peak_excess = o.colour_key.min_peak_excess;
  photometry.centroid_sigma_floor_px = o.centroid_sigma_floor_px;
  if (d.colour && !d.colour_keyed) {
    photometry.plane_weights_bgr = PlaneWeights(o.channel);
    for (int ch = 0; ch < 3; ++ch) {
      if (photometry.plane_weights_bgr[ch] == 0.0) continue;
      const PixelNoiseEstimate noise = MeasurePixelNoise(all_planes[ch]);
      photometry.plane_noise_bgr[ch] = noise.sigma;
      photometry.plane_noise_level_bgr[ch] = noise.level;
    }
  }
  photometry.centre_on_core = false;  // on the accepted blobs only (ScanBand)
  photometry.max_elongation = o.max_elongation;
  photometry.live = live;
  const BandScan scan{
      o,
      photometry,
      channel,
      all_planes,
      roi,
      margin,
      o.max_area_px > 0 ? o.max_area_px : std::max(o.min_area_px, roi.area() / 20),
      full_scale};
  std::vector<Blob> accepted;
  std::vector<int> completed_area_px;
  for (const auto& rows : bands)
    ScanBand(scan, rows, ws, &d, &accepted, &completed_area_px);
  d.blobs = LightsOf(std::move(accepted), completed_area_px, o, &d);
  return d;
}

}  // namespace

}  // namespace dockbench::lights

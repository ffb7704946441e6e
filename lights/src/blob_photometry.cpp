#include "blob_photometry.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core_centre.h"
#include "cut_disc.h"
#include "median.h"
#include "windowed_centroid.h"

namespace dockbench::lights::internal {
namespace {

// What touched a core pulled its bright pixels' centroid away from the
// core's centre; the centre is good to this fraction of that pull (drawn
// lights beside a bar: the error's rms per axis over the stated sigma's
// 0.98 with this term alone; docs/lights.md).
constexpr double kPullSigma = 0.23;
// A light cut by the edge with less than this share of its disc in view is
// a cap: its circle's centre is then off by more than the fit states
// (rendered lights crossing the edge: within the fit's sigma down to a
// quarter of the disc, up to 3.6 of its sigmas off below it).
constexpr double kMinCutDiscShare = 0.25;
// A core that runs on into a structure as bright as itself (core_centre.h's
// merged) is cut by it wherever it is measured: rendered LEDs on a white rim
// err by an rms 1.26 px per axis. Its sigma gains this times the share of
// its outline the structure touches: renders' rms error per axis over rms
// sigma 0.99 (tests/lights/rendered_core_test.cpp); on the footage's
// touching and merged labels the distance over the sigma has a median
// 0.72-0.75 (1.18 where right: conservative there), drawn lights beside a
// bar 0.48 per axis (docs/lights.md).
constexpr double kMergedSigmaPx = 2.5;
// How far a pure-colour light's excess centroid may move its keyed one
// (RefineByExcess). The keyed centroid of a flat weakest channel is the
// centroid of that channel's few brightest pixels (one, at worst): its
// noise's, anywhere in the blob (on the renders 0.3-0.4 px off at the
// median, 1.94 px at worst, then lost to the matcher or weighed at 5
// sigma), or a white rim's pixel at the blob's edge (1.5-4 px off). Within
// the blob's radius sqrt(area / pi) and a pixel, the excess centroid was
// within 0.01 px of the truth there. Where it lies on a structure instead
// (the footage's washed-out cores beside the rim) it is farther (below);
// the footage's lights are the same with this reach or 1.5 px.
constexpr double kExcessReachMinPx = 1.5;
constexpr double kExcessReachMaxPx = 5.0;
// An unkeyed light's windowed centroid (windowed_centroid.h): the window's
// sigma in the weighted blob's own (its second moments'), at least
// kMinSpotWindowPx (1.5: the rendered coastal approach's per-frame position
// RMS 1.5 mm, with 1.0 1.7, the thresholded centroid's 2.7). Only for a
// blob whose own sigma is at most kMaxSpotSpreadPx: a larger light's
// threshold edge errs by little for its size, and a wider window reaches
// what lies beside it (the pool footage's halos by the rim, unkeyed: 4.2 ->
// 7.1 px median from the independent labels with no limit, 4.3 with this
// one; with 3 px the rendered approaches' near lights kept the thresholded
// centroid's pessimistic sigma; docs/lights.md).
constexpr double kSpotWindowWidths = 1.5;
constexpr double kMinSpotWindowPx = 0.7;
constexpr double kMaxSpotSpreadPx = 6.0;

double PixelValue(const cv::Mat& m, int r, int c) {
  return m.depth() == CV_8U ? m.at<std::uint8_t>(r, c) : m.at<std::uint16_t>(r, c);
}

// The median of the unlabelled pixels on the ring `margin` outside box, or
// fallback when fewer than four of them are in the plane. buffer: reused
// across the calls of one blob.
double LocalBackground(const cv::Mat& plane, const cv::Mat& labels, const cv::Rect& box,
                       int margin, double fallback, std::vector<double>* buffer) {
  const cv::Rect grown(box.x - margin, box.y - margin, box.width + 2 * margin,
                       box.height + 2 * margin);
  std::vector<double>& values = *buffer;
  values.clear();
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
  return values.size() >= 4 ? UpperMedian(&values) : fallback;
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

}  // namespace

// A centroid's sigma per axis from its weights: the noise term (each
// weighing pixel's noise variance times its squared distance from the
// centroid, over the squared flux: noise_u, noise_v) and where the light
// falls inside those pixels. The noise term alone
// states a core of one or two pixels exact (no spread), yet its centre is
// anywhere in them, uniform over one pixel (1/12 px^2 per axis); over n_eff
// = w_sum^2 / w2_sum weighing pixels that falls as 1 / n_eff^2, a sampled
// spot's centroid losing its pixel grid fast as the spot grows. The power
// was chosen on rendered approaches with truth (docs/lights.md, "A centre's
// pixel grid"): 1 states well-sampled lights at 2-3 times their error.
double CentroidSigma(const PhotometryContext& x, double noise_u, double noise_v,
                     double w_sum, double w2_sum) {
  const double inverse_n_eff = w2_sum / (w_sum * w_sum);
  const double var_pixel = inverse_n_eff * inverse_n_eff / 12.0;
  const double var_u = noise_u / (w_sum * w_sum) + var_pixel;
  const double var_v = noise_v / (w_sum * w_sum) + var_pixel;
  return std::max(x.centroid_sigma_floor_px, std::sqrt(0.5 * (var_u + var_v)));
}

// A pixel's shot-noise variance beyond the frame's (sigma_n, measured on the
// background): photon noise grows with the signal, so a bright light's
// flanks are noisier than the water around it. x.shot_noise is its sigma at
// full scale, a fraction of it (the renderer's convention).
double ShotVariance(const PhotometryContext& x, double value) {
  const double s = x.shot_noise * x.full_scale;
  return s * s * std::max(0.0, value) / x.full_scale;
}

double ReadVariance(const PhotometryContext& x, double noise, double level) {
  return std::max(0.0, noise * noise - ShotVariance(x, level));
}

namespace {

// The noise term's sums over a centroid's weighing pixels: their squared
// distances from it per axis, and the same weighed by each pixel's shot
// variance; the frame's noise variance (var_n, the same for every pixel)
// multiplies the first at the end.
struct NoiseSums {
  double spread_u = 0.0, spread_v = 0.0, shot_u = 0.0, shot_v = 0.0;
  void Add(double du, double dv, double shot_variance) {
    const double du2 = du * du, dv2 = dv * dv;
    spread_u += du2;
    spread_v += dv2;
    shot_u += du2 * shot_variance;
    shot_v += dv2 * shot_variance;
  }
  double Sigma(const PhotometryContext& x, double var_n, double w_sum,
               double w2_sum) const {
    return CentroidSigma(x, var_n * spread_u + shot_u, var_n * spread_v + shot_v, w_sum,
                         w2_sum);
  }
};

// A keyed light of one pure colour (a render's; an LED too dim or far to
// saturate into white) has a flat weakest channel, and the keyed centroid,
// the top fifth of that channel, is a centroid of its noise (0.3-0.4 px off
// on the clear-water renders, and stated about so). Its colour's excess
// over the weakest channel, with the excess just beyond the key (the
// light's own fall-off; a white structure has none), is the light itself:
// that centroid, its sigma (noise and pixel grid, as Measure's), the
// excess's local level and the weighted excess's spread (RMS per axis).
// false where no excess is above its surroundings.
struct ExcessCentroidResult {
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  // crop pixels
  double sigma_px = 0.0, background = 0.0, spread_px = 0.0;
};

template <typename Pixel>
bool ExcessCentroid(const BandCrop& crop, int k, const cv::Rect& box,
                    const cv::Rect& area, const PhotometryContext& x,
                    ExcessCentroidResult* out) {
  const cv::Mat& labels = *crop.labels;
  std::vector<double> ring;
  const double bg = LocalBackground(crop.excess, labels, box, 3, 0.0, &ring);
  const double rim_level = 3.0 * x.sigma_n;
  const auto weighs = [&](int label, double w) {
    return (label == k || (label == 0 && w > rim_level)) && w > 0.0;
  };
  double w_sum = 0.0, w2_sum = 0.0, wu = 0.0, wv = 0.0;
  for (int r = area.y; r < area.y + area.height; ++r) {
    const int* label = labels.ptr<int>(r);
    const Pixel* value = crop.excess.ptr<Pixel>(r);
    for (int c = area.x; c < area.x + area.width; ++c) {
      const double w = static_cast<double>(value[c]) - bg;
      if (!weighs(label[c], w)) continue;
      w_sum += w;
      w2_sum += w * w;
      wu += w * c;
      wv += w * r;
    }
  }
  if (!(w_sum > 0.0)) return false;
  const Eigen::Vector2d centre(wu / w_sum, wv / w_sum);
  // The excess is a difference of two channels, each with its pixels' noise
  // and its own level's shot noise (the light's channel is the excess over
  // the weakest one). The frame's spread counts the scene: on the renders
  // 1.48 counts where each channel's pixels have 1.05-1.16, and the sigma
  // stated the centres at 1.25-1.30 times their error
  // (docs/tracking-renders.md).
  NoiseSums noise;
  double spread2 = 0.0;
  for (int r = area.y; r < area.y + area.height; ++r) {
    const int* label = labels.ptr<int>(r);
    const Pixel* value = crop.excess.ptr<Pixel>(r);
    const Pixel* weakest = crop.channel.ptr<Pixel>(r);
    for (int c = area.x; c < area.x + area.width; ++c) {
      const double w = static_cast<double>(value[c]) - bg;
      if (!weighs(label[c], w)) continue;
      const double low = static_cast<double>(weakest[c]);
      noise.Add(c - centre.x(), r - centre.y(),
                ShotVariance(x, low) + ShotVariance(x, low + value[c]));
      spread2 +=
          w * ((c - centre.x()) * (c - centre.x()) + (r - centre.y()) * (r - centre.y()));
    }
  }
  const double var_n = x.excess_noise > 0.0 ? x.excess_noise * x.excess_noise
                                            : 2.0 * x.sigma_n * x.sigma_n;
  out->centre_px = centre;
  out->sigma_px = noise.Sigma(x, var_n, w_sum, w2_sum);
  out->background = bg;
  out->spread_px = std::sqrt(0.5 * spread2 / w_sum);
  return true;
}

// The excess centroid replaces the weakest channel's only where it refines
// it, within the reach above: on the pool footage a real core washed out
// against the rim has as flat a weakest channel, and its excess lies on the
// rim's side (frame 6402's light 3: 19 px; taken, the frame lost its pose).
// Where the excess is a small spot its centre is then taken again through a
// Gaussian window, as an unkeyed light's (windowed_centroid.h): the
// thresholded centroid's pixel-grid term, fitted on renders whose disc
// edges aliased, stated the clear-water renders' pure-colour lights at 4-9
// m at 1.1-1.5 times their error (docs/lights.md, "A pure colour's window").
template <typename Pixel>
void RefineByExcess(const BandCrop& crop, int k, const cv::Rect& box,
                    const cv::Rect& area, const PhotometryContext& x, Blob* b) {
  ExcessCentroidResult excess;
  if (!ExcessCentroid<Pixel>(crop, k, box, area, x, &excess)) return;
  Eigen::Vector2d centre = excess.centre_px;
  double sigma = excess.sigma_px;
  if (excess.spread_px <= kMaxSpotSpreadPx) {
    const WindowedCentroidResult windowed =
        WindowedCentroid(crop, k, excess.background,
                         std::max(kMinSpotWindowPx, kSpotWindowWidths * excess.spread_px),
                         centre, x, WindowedSignal::kExcess);
    if (windowed.ok) {
      centre = windowed.centre_px;
      sigma = windowed.sigma_px;
    }
  }
  centre += Eigen::Vector2d(crop.offset.x, crop.offset.y);
  const double reach = std::clamp(std::sqrt(b->area_px / M_PI) + 1.0, kExcessReachMinPx,
                                  kExcessReachMaxPx);
  if ((centre - b->centroid_px).norm() > reach) return;
  b->centroid_px = centre;
  b->centroid_sigma_px = sigma;
}

// A thresholded light cut by the edge: across each cut edge the circle's
// centre through the outline's uncut part, along it the centroid, which the
// cut does not move. A cap (less than kMinCutDiscShare of its circle in
// view, or no circle found) keeps its centroid, placed only to about its own
// length along the edge as its share goes to nothing: the same chord
// belongs to a small disc just beyond the edge or a large one far beyond.
void CentreCutDisc(const CutDiscFit& disc, const CutEdges& edges, const cv::Rect& box,
                   const cv::Point& offset, Blob* b) {
  const double along_px = edges.across_u() && edges.across_v()
                              ? std::max(box.width, box.height)
                          : edges.across_u() ? box.height
                                             : box.width;
  const double share =
      disc.ok ? b->area_px / (M_PI * disc.radius_px * disc.radius_px) : 0.0;
  // The circle's centre stands only where the disc is in view enough to
  // place it: beyond the edge by at most half the blob's own extent across
  // it (a quarter of a disc in view puts it 0.4 radii beyond).
  // How far the centre lies beyond an edge line (0 on its inner side).
  auto beyond = [](bool low_edge, double edge, double c) {
    return std::max(0.0, low_edge ? edge - c : c - edge);
  };
  const bool beyond_u = edges.across_u() &&
                        beyond(edges.left, edges.u, disc.centre_px.x()) > 0.5 * box.width;
  const bool beyond_v = edges.across_v() &&
                        beyond(edges.top, edges.v, disc.centre_px.y()) > 0.5 * box.height;
  if (share < kMinCutDiscShare || beyond_u || beyond_v) {
    b->centroid_sigma_px =
        std::max(b->centroid_sigma_px,
                 along_px * (1.0 - std::min(share, kMinCutDiscShare) / kMinCutDiscShare));
    b->centroid_sigma_px = std::max(b->centroid_sigma_px, 0.25 * along_px);
    return;
  }
  double across_sigma = 0.0;
  if (edges.across_u()) {
    b->centroid_px.x() = disc.centre_px.x() + offset.x;
    across_sigma = disc.sigma_px.x();
  }
  if (edges.across_v()) {
    b->centroid_px.y() = disc.centre_px.y() + offset.y;
    across_sigma = std::max(across_sigma, disc.sigma_px.y());
  }
  b->centroid_sigma_px = std::max(b->centroid_sigma_px, across_sigma);
}

// The pixel loops read rows through pointers of the crop's depth: a
// per-pixel Mat::at with a depth test cost a sixth of the detection.
template <typename Pixel>
Photometry Measure(const BandCrop& crop, int k, const PhotometryContext& x, Blob* b) {
  Photometry out;
  const cv::Mat& labels = *crop.labels;
  const cv::Rect& box = b->bbox;
  double peak_excess = 0.0;
  b->peak = 0.0;
  for (int r = box.y; r < box.y + box.height; ++r) {
    const int* label = labels.ptr<int>(r);
    const Pixel* value = crop.channel.ptr<Pixel>(r);
    const Pixel* excess = x.colour_keyed ? crop.excess.ptr<Pixel>(r) : nullptr;
    for (int c = box.x; c < box.x + box.width; ++c)
      if (label[c] == k) {
        b->peak = std::max(b->peak, static_cast<double>(value[c]));
        if (excess) peak_excess = std::max(peak_excess, static_cast<double>(excess[c]));
      }
  }
  b->saturated = b->peak >= x.full_scale;
  if (x.colour_keyed && peak_excess < x.min_peak_excess * x.full_scale) {
    out.rejected = "weakly coloured";
    return out;
  }
  std::vector<double> ring;  // LocalBackground's buffer
  const double channel_bg =
      LocalBackground(crop.channel, labels, box, 3, x.background_median, &ring);
  double bg = channel_bg;
  // A keyed blob's core: pixels within 20 % of its peak in the weakest
  // channel. A halo's far side may lie on a bright rim or vane that lifts
  // this channel too, but not to the core's level.
  if (x.colour_keyed) bg = std::max(bg, 0.8 * b->peak);
  // The blob plus its rim: pixels just outside the threshold still carry
  // the light's flux and, left out, bias the centroid towards the brighter side.
  const int m = 2;
  const cv::Rect area =
      cv::Rect(box.x - m, box.y - m, box.width + 2 * m, box.height + 2 * m) &
      cv::Rect(0, 0, crop.rect.width, crop.rect.height);
  // Both passes below weigh the same pixels: the component's own, and
  // unlabelled rim pixels clearly above the background.
  // A keyed blob is the whole light, core and halo: a rim pixel outside it
  // is other structure (the bright rim a halo touches), not the light.
  const double rim_level = 3.0 * x.sigma_n;
  auto weighed = [&](int label, double w) {
    return label == k || (!x.colour_keyed && label == 0 && w > rim_level);
  };
  double w_sum = 0.0, w2_sum = 0.0, wu = 0.0, wv = 0.0;
  for (int r = area.y; r < area.y + area.height; ++r) {
    const int* label = labels.ptr<int>(r);
    const Pixel* value = crop.channel.ptr<Pixel>(r);
    for (int c = area.x; c < area.x + area.width; ++c) {
      const double w = static_cast<double>(value[c]) - bg;
      if (!weighed(label[c], w)) continue;
      if (w <= 0.0) continue;
      w_sum += w;
      w2_sum += w * w;
      wu += w * c;
      wv += w * r;
    }
  }
  if (!(w_sum > 0.0)) {
    out.rejected = "no flux above the local background";
    return out;
  }
  const double u = wu / w_sum, v = wv / w_sum;
  double suu = 0.0, svv = 0.0, suv = 0.0;
  NoiseSums noise;
  Outline outline;
  Eigen::Vector3d colour = Eigen::Vector3d::Zero();
  const Pixel* plane_rows[3] = {nullptr, nullptr, nullptr};
  for (int r = area.y; r < area.y + area.height; ++r) {
    const int* label = labels.ptr<int>(r);
    const Pixel* value = crop.channel.ptr<Pixel>(r);
    if (x.colour)
      for (int ch = 0; ch < 3; ++ch) plane_rows[ch] = crop.planes[ch].ptr<Pixel>(r);
    for (int c = area.x; c < area.x + area.width; ++c) {
      const double w = static_cast<double>(value[c]) - bg;
      if (!weighed(label[c], w)) continue;
      if (w > 0.0) {
        suu += w * (c - u) * (c - u);
        svv += w * (r - v) * (r - v);
        suv += w * (c - u) * (r - v);
      }
      // A keyed blob's centroid uses its core alone: only those pixels'
      // noise counts.
      if (w > 0.0 || !x.colour_keyed)
        noise.Add(c - u, r - v, ShotVariance(x, static_cast<double>(value[c])));
      if (label[c] != k) continue;
      outline.Add(c, r);
      if (x.colour)
        for (int ch = 0; ch < 3; ++ch)
          colour[ch] += static_cast<double>(plane_rows[ch][c]);
    }
  }
  if (x.colour) {
    for (int ch = 0; ch < 3; ++ch)
      colour[ch] =
          std::max(0.0, colour[ch] / b->area_px -
                            LocalBackground(crop.planes[ch], labels, box, 3, 0.0, &ring));
  } else {
    colour.setConstant(b->peak - bg);
  }
  b->colour_bgr = colour;
  b->flux = w_sum;
  b->centroid_px = Eigen::Vector2d(u + crop.offset.x, v + crop.offset.y);
  b->centroid_sigma_px = noise.Sigma(x, x.sigma_n * x.sigma_n, w_sum, w2_sum);
  // Second moments of the weighted blob; a pixel's own extent (1/12) keeps
  // one-pixel-wide blobs finite.
  Eigen::Matrix2d moments;
  moments << suu / w_sum + 1.0 / 12.0, suv / w_sum, suv / w_sum, svv / w_sum + 1.0 / 12.0;
  const Eigen::Vector2d ev =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(moments).eigenvalues();
  b->elongation = std::sqrt(ev[1] / std::max(ev[0], 1e-12));
  // Touching the region's edge: the light may continue outside it.
  const cv::Rect& live = x.live;
  const cv::Rect& cr = crop.rect;
  CutEdges edges;  // in crop coordinates, as the outline's sums
  edges.left = box.x + cr.x <= live.x;
  edges.top = box.y + cr.y <= live.y;
  edges.right = box.x + cr.x + box.width >= live.x + live.width;
  edges.bottom = box.y + cr.y + box.height >= live.y + live.height;
  edges.u = edges.left ? live.x - 0.5 - cr.x : live.x + live.width - 0.5 - cr.x;
  edges.v = edges.top ? live.y - 0.5 - cr.y : live.y + live.height - 0.5 - cr.y;
  b->border_cut = edges.across_u() || edges.across_v();
  out.shape_elongation = b->elongation;
  out.completed_area_px = b->area_px;
  if (b->border_cut) {
    if (x.colour_keyed) {
      // Keyed halos keep their centroid at a quarter of the radius: with the
      // circle, 5 of the 12 labelled pool frames of
      // PoolFootage.LabeledLightsAreFoundAndNamed lost a cut light
      // (docs/lights.md, "A light cut by the edge").
      b->centroid_sigma_px =
          std::max(b->centroid_sigma_px, 0.25 * std::sqrt(b->area_px / M_PI));
    } else {
      CentreCutDisc(FitCutDisc(labels, k, box, edges), edges, box, crop.offset, b);
    }
    // A cut disc passes the shape test, and the colour key's area test
    // counts it with its mirror image.
    if (IsCutDisc(outline, edges, x.max_elongation)) {
      out.shape_elongation = 1.0;
      out.completed_area_px *= (edges.across_u() ? 2 : 1) * (edges.across_v() ? 2 : 1);
    }
  }
  const double spread = std::sqrt(std::max(0.0, 0.5 * (suu + svv) / w_sum));
  if (!x.colour_keyed && !b->border_cut && spread <= kMaxSpotSpreadPx) {
    const WindowedCentroidResult windowed = WindowedCentroid(
        crop, k, bg, std::max(kMinSpotWindowPx, kSpotWindowWidths * spread),
        Eigen::Vector2d(u, v), x);
    if (windowed.ok) {
      b->centroid_px = windowed.centre_px + Eigen::Vector2d(crop.offset.x, crop.offset.y);
      b->centroid_sigma_px = windowed.sigma_px;
    }
  }
  if (x.colour_keyed && !b->border_cut &&
      b->peak - channel_bg < kMinCoreContrast * x.full_scale)
    RefineByExcess<Pixel>(crop, k, box, area, x, b);
  if (x.colour_keyed && x.centre_on_core) CentreOnCore(crop, k, x, b);
  return out;
}

}  // namespace

int ColourIndex(const std::string& colour) {
  return colour == "blue" ? 0 : colour == "green" ? 1 : colour == "red" ? 2 : -1;
}

void KeyChannels(const std::vector<cv::Mat>& planes, const ColourKeyOptions& key,
                 double full_scale, cv::Mat* weakest, cv::Mat* excess, cv::Mat* bright,
                 cv::Mat* keyed) {
  const int light = ColourIndex(key.colour);
  cv::min(planes[(light + 1) % 3], planes[(light + 2) % 3], *weakest);
  cv::subtract(planes[light], *weakest, *excess);
  cv::compare(planes[light], key.min_level * full_scale, *bright, cv::CMP_GE);
  cv::compare(*excess, key.min_excess * full_scale, *keyed, cv::CMP_GE);
  cv::bitwise_and(*keyed, *bright, *keyed);
}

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

void CentreOnCore(const BandCrop& crop, int k, const PhotometryContext& x, Blob* b) {
  std::vector<double> ring;
  const double local_bg =
      LocalBackground(crop.channel, *crop.labels, b->bbox, 3, x.background_median, &ring);
  const Eigen::Vector2d offset(crop.offset.x, crop.offset.y);
  const CoreCentreResult core =
      CoreCentre(crop.channel, *crop.labels, k, b->bbox, b->centroid_px - offset,
                 local_bg, local_bg + kMinCoreContrast * x.full_scale);
  b->centroid_px = core.centre_px + offset;
  // hypot(x, 0) is x: an unmerged core gains nothing from the second term.
  b->centroid_sigma_px =
      std::hypot(std::hypot(b->centroid_sigma_px, kPullSigma * core.pull_px),
                 kMergedSigmaPx * core.merged_fraction);
}

Photometry MeasureBlob(const BandCrop& crop, int k, const PhotometryContext& context,
                       Blob* b) {
  return crop.channel.depth() == CV_8U ? Measure<std::uint8_t>(crop, k, context, b)
                                       : Measure<std::uint16_t>(crop, k, context, b);
}

}  // namespace dockbench::lights::internal

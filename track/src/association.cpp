#include "association.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

namespace dockbench::track::internal {
namespace {

struct Predicted {
  bool ok = false;
  PredictedLight light;    // pixel, H P H^T, depth
  double layout_px = 0.0;  // layout_sigma_mm's pixel equivalent at its depth
};

Predicted PredictLight(const CameraModel& camera, const TrackState& x,
                       const Eigen::Vector3d& point, const TrackerOptions& options) {
  Predicted p;
  p.ok = PredictLightAt(camera, x, point, &p.light);
  if (!p.ok) return p;
  const double depth_mm = p.light.depth_mm;
  const double focal_px = 0.5 * (camera.fx_px + camera.fy_px);
  p.layout_px = depth_mm > 0.0 ? focal_px * options.layout_sigma_mm / depth_mm : 0.0;
  return p;
}

// A blob's sigma as the update weighs it (TrackerOptions::sigma_floor_px,
// layout_sigma_mm).
double EffectiveSigma(const Predicted& p, const TrackBlob& blob,
                      const TrackerOptions& options) {
  const double s = std::max(blob.sigma_px, options.sigma_floor_px);
  return std::hypot(s, p.layout_px);
}

double MahalanobisSq(const Predicted& p, const TrackBlob& blob,
                     const TrackerOptions& options) {
  Eigen::Matrix2d S = p.light.covariance;
  S.diagonal().array() += std::pow(EffectiveSigma(p, blob, options), 2);
  const Eigen::Vector2d r = blob.pixel_px - p.light.pixel_px;
  const Eigen::LDLT<Eigen::Matrix2d> ldlt(S);
  const double d = r.dot(ldlt.solve(r));
  return std::isfinite(d) ? d : std::numeric_limits<double>::infinity();
}

void Take(const Layout& layout, int light, int blob, const TrackFrame& frame,
          const Predicted& p, double d2, bool used, const TrackerOptions& options,
          Association* out) {
  LightUse use;
  use.light_id = layout.landmarks[light].id;
  use.blob = blob;
  use.pixel_px = frame.blobs[blob].pixel_px;
  use.predicted_px = p.light.pixel_px;
  use.mahalanobis_sq = d2;
  use.used = used;
  out->lights.push_back(use);
  if (!used) return;
  LightMeasurement m;
  m.point_in_station_mm = layout.landmarks[light].position_in_station_mm;
  m.pixel_px = frame.blobs[blob].pixel_px;
  m.sigma_px = EffectiveSigma(p, frame.blobs[blob], options);
  m.noise_sigma_px = std::max(frame.blobs[blob].sigma_px, options.sigma_floor_px);
  m.landmark = light;
  out->measurements.push_back(m);
}

Association ByIds(const CameraModel& camera, const Layout& layout, const TrackState& x,
                  const TrackFrame& frame, double gate_sq,
                  const TrackerOptions& options) {
  Association out;
  for (int b = 0; b < static_cast<int>(frame.blobs.size()); ++b) {
    const int light = layout.IndexOf(frame.blobs[b].light_id);
    const Predicted p =
        light >= 0 ? PredictLight(camera, x,
                                  layout.landmarks[light].position_in_station_mm, options)
                   : Predicted{};
    if (!p.ok) {
      out.unassociated_blobs.push_back(b);
      continue;
    }
    const double d2 = MahalanobisSq(p, frame.blobs[b], options);
    Take(layout, light, b, frame, p, d2, d2 <= gate_sq, options, &out);
  }
  return out;
}

Association ByPrediction(const CameraModel& camera, const Layout& layout,
                         const TrackState& x, const TrackFrame& frame, double gate_sq,
                         const TrackerOptions& options) {
  Association out;
  const int n_lights = static_cast<int>(layout.landmarks.size());
  const int n_blobs = static_cast<int>(frame.blobs.size());
  std::vector<Predicted> predicted(n_lights);
  for (int l = 0; l < n_lights; ++l)
    predicted[l] =
        PredictLight(camera, x, layout.landmarks[l].position_in_station_mm, options);
  struct Pair {
    double d2;
    int light, blob;
  };
  std::vector<Pair> pairs;
  std::vector<Pair> nearest(n_blobs, {std::numeric_limits<double>::infinity(), -1, -1});
  for (int l = 0; l < n_lights; ++l) {
    if (!predicted[l].ok) continue;
    for (int b = 0; b < n_blobs; ++b) {
      const double d2 = MahalanobisSq(predicted[l], frame.blobs[b], options);
      if (d2 < nearest[b].d2) nearest[b] = {d2, l, b};
      if (d2 <= gate_sq) pairs.push_back({d2, l, b});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.d2 < b.d2 || (a.d2 == b.d2 && (a.light < b.light ||
                                            (a.light == b.light && a.blob < b.blob)));
  });
  std::vector<bool> light_taken(n_lights, false), blob_taken(n_blobs, false);
  for (const Pair& p : pairs) {
    if (light_taken[p.light] || blob_taken[p.blob]) continue;
    light_taken[p.light] = blob_taken[p.blob] = true;
    Take(layout, p.light, p.blob, frame, predicted[p.light], p.d2, true, options, &out);
  }
  for (int b = 0; b < n_blobs; ++b) {
    if (blob_taken[b]) continue;
    const Pair& near = nearest[b];
    if (near.light >= 0 && !light_taken[near.light]) {
      light_taken[near.light] = true;
      Take(layout, near.light, b, frame, predicted[near.light], near.d2, false, options,
           &out);
    } else {
      out.unassociated_blobs.push_back(b);
    }
  }
  return out;
}

}  // namespace

Association Associate(const CameraModel& camera, const Layout& layout,
                      const TrackState& predicted, const TrackFrame& frame, bool by_ids,
                      double gate_sq, const TrackerOptions& options) {
  return by_ids ? ByIds(camera, layout, predicted, frame, gate_sq, options)
                : ByPrediction(camera, layout, predicted, frame, gate_sq, options);
}

}  // namespace dockbench::track::internal

#include "dockbench/layout/detectability.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dockbench::layout {

double ReceivedIrradiance(double relative_intensity, double attenuation_per_m,
                          double range_m) {
  return relative_intensity * std::exp(-attenuation_per_m * range_m) /
         (range_m * range_m);
}

double MaxUsableRangeM(const Envelope& e, const WaterType& water) {
  // Irradiance falls monotonically with range: bisect on [1 mm, 10 km].
  double lo = 1e-3, hi = 1e4;
  if (ReceivedIrradiance(e.light_relative_intensity, water.attenuation_per_m, hi) >=
      e.detection_threshold)
    return hi;
  if (ReceivedIrradiance(e.light_relative_intensity, water.attenuation_per_m, lo) <
      e.detection_threshold)
    return 0.0;
  for (int it = 0; it < 200 && hi - lo > 1e-9 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (ReceivedIrradiance(e.light_relative_intensity, water.attenuation_per_m, mid) >=
             e.detection_threshold
         ? lo
         : hi) = mid;
  }
  return lo;
}

Detectability EvaluateDetectability(const CameraModel& camera, const Layout& layout,
                                    const Rigid3d& cam_from_station, const Envelope& e,
                                    const WaterType& water) {
  Detectability d;
  d.num_lights = static_cast<int>(layout.landmarks.size());
  d.min_irradiance = std::numeric_limits<double>::infinity();
  d.min_separation_px = std::numeric_limits<double>::infinity();
  const Rigid3d station_from_cam = cam_from_station.Inverse();
  const Eigen::Vector3d camera_in_station = station_from_cam.translation;
  std::vector<Eigen::Vector2d> pixels;
  for (const auto& l : layout.landmarks) {
    const Eigen::Vector3d X = cam_from_station * l.position_in_station_mm;
    const auto px = Project(camera, X);
    d.light_detected.push_back(false);
    if (!px) continue;
    pixels.push_back(*px);
    const bool inside = camera.InImage(*px);
    d.in_image += inside;
    const double half = l.emission_half_angle_deg > 0.0 ? l.emission_half_angle_deg
                                                        : e.emission_half_angle_deg;
    const bool facing = OffEmissionAxisDeg(l, camera_in_station) <= half;
    d.facing += facing;
    const double range_m = X.norm() / 1000.0;
    const double blob =
        std::max(e.min_blob_px, camera.fx_px * e.light_diameter_mm / X.norm());
    d.blob_diameter_px = std::max(d.blob_diameter_px, blob);
    if (facing) {
      const double irradiance = ReceivedIrradiance(e.light_relative_intensity,
                                                   water.attenuation_per_m, range_m);
      d.min_irradiance = std::min(d.min_irradiance, irradiance);
      const bool detected = inside && irradiance >= e.detection_threshold;
      d.detected += detected;
      d.light_detected.back() = detected;
    }
  }
  for (std::size_t i = 0; i < pixels.size(); ++i)
    for (std::size_t j = i + 1; j < pixels.size(); ++j)
      d.min_separation_px = std::min(d.min_separation_px, (pixels[i] - pixels[j]).norm());
  if (!std::isfinite(d.min_irradiance)) d.min_irradiance = 0.0;
  d.separable = d.min_separation_px > d.blob_diameter_px;
  return d;
}

}  // namespace dockbench::layout

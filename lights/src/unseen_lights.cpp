#include "dockbench/lights/unseen_lights.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace dockbench::lights {

UnseenLights CountUnseenLights(const CameraModel& camera, const Layout& layout,
                               const std::vector<Blob>& blobs,
                               const LightAssignment& assignment) {
  UnseenLights u;
  double radius_px = 0.0;
  for (int b : assignment.blob_of_light) {
    if (b < 0 || b >= static_cast<int>(blobs.size())) continue;
    ++u.seen;
    radius_px = std::max(radius_px, std::sqrt(blobs[b].area_px / M_PI));
  }
  u.margin_px = std::max(16.0, radius_px);
  const Eigen::Vector3d camera_in_station =
      assignment.cam_from_station.Inverse().translation;
  for (std::size_t l = 0; l < layout.landmarks.size(); ++l) {
    if (l < assignment.blob_of_light.size() && assignment.blob_of_light[l] >= 0) continue;
    const Landmark& light = layout.landmarks[l];
    const Eigen::Vector3d p_cam =
        assignment.cam_from_station * light.position_in_station_mm;
    if (!(p_cam.z() > 0.0)) continue;
    const double half_deg =
        light.emission_half_angle_deg > 0.0 ? light.emission_half_angle_deg : 90.0;
    if (OffEmissionAxisDeg(light, camera_in_station) >= half_deg) continue;
    const auto px = Project(camera, p_cam);
    if (!px) continue;
    const double m = u.margin_px;
    if (px->x() < m || px->y() < m || px->x() > camera.width_px - m ||
        px->y() > camera.height_px - m)
      continue;
    u.unseen.push_back(light.id);
  }
  return u;
}

void RefuseUnseenLights(const CameraModel& camera, const Layout& layout,
                        const std::vector<Blob>& blobs, double max_unseen_per_seen,
                        MatchResult* match) {
  const UnseenLights u = CountUnseenLights(camera, layout, blobs, match->best);
  if (u.unseen.empty() ||
      static_cast<double>(u.unseen.size()) <= max_unseen_per_seen * u.seen)
    return;
  std::string ids;
  for (int id : u.unseen) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
  match->message = "the best assignment (" + std::to_string(u.seen) +
                   " lights) puts light(s) " + ids +
                   " in clear view where the image has none: not the station";
  match->status = MatchStatus::kUnseenLights;
  match->alternatives.clear();
}

}  // namespace dockbench::lights

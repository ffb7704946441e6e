// Trajectories with truth for the tracker's tests and benchmark: a camera
// whose motion is the tracker's own model (white acceleration in its axes),
// and a docking approach with surge, sway, heave and yaw/pitch oscillation
// down to contact; each frame's light pixels with Gaussian noise.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "dockbench/pose/camera.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/rigid3.h"
#include "dockbench/render/trajectory.h"
#include "dockbench/track/tracker.h"

namespace dockbench::track_sim {

struct TruthFrame {
  double time_s = 0.0;
  Eigen::Matrix3d R_station_cam = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_station_cam_mm = Eigen::Vector3d::Zero();
  Rigid3d CamFromStation() const {
    Rigid3d out;
    out.rotation = R_station_cam.transpose();
    out.translation = -out.rotation * p_station_cam_mm;
    return out;
  }
};

// Singer's accelerations for RandomWalk (tracker.h's manoeuvre_* units).
struct Manoeuvre {
  double accel_m_s2 = 0.0, angular_deg_s2 = 0.0, time_s = 1.0;
};

// The model's own motion from a start's rates: body rates driven by white acceleration of
// the given densities (tracker.h's units), integrated in 50 sub-steps a frame; with a
// manoeuvre, Singer's accelerations too, each started from its stationary spread.
inline std::vector<TruthFrame> RandomWalk(std::mt19937_64& rng, int frames, double fps,
                                          double accel_m_s2, double angular_deg_s2,
                                          const Eigen::Vector3d& start_mm,
                                          const Eigen::Vector3d& velocity_mm_s,
                                          const Eigen::Vector3d& rate_rad_s,
                                          const Manoeuvre& manoeuvre = {}) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const auto draw = [&](double sigma) {
    // Braces: the draws in order.
    return Eigen::Vector3d{sigma * n01(rng), sigma * n01(rng), sigma * n01(rng)};
  };
  const int sub = 50;
  const double h = 1.0 / (fps * sub);
  const double sa = 1000.0 * accel_m_s2 / std::sqrt(h);
  const double sw = angular_deg_s2 * M_PI / 180.0 / std::sqrt(h);
  // Singer: a' = -a / tau + white of density 2 sigma^2 / tau, exactly over h.
  const double ma = 1000.0 * manoeuvre.accel_m_s2;
  const double mw = manoeuvre.angular_deg_s2 * M_PI / 180.0;
  const double decay = std::exp(-h / manoeuvre.time_s);
  const double kick = std::sqrt(1.0 - decay * decay);
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), alpha = a;
  if (ma > 0.0) a = draw(ma);
  if (mw > 0.0) alpha = draw(mw);
  TruthFrame x;
  x.p_station_cam_mm = start_mm;
  Eigen::Vector3d v = velocity_mm_s, w = rate_rad_s;
  std::vector<TruthFrame> out;
  for (int f = 0; f < frames; ++f) {
    x.time_s = f / fps;
    out.push_back(x);
    for (int s = 0; s < sub; ++s) {
      x.p_station_cam_mm += x.R_station_cam * v * h;
      x.R_station_cam = x.R_station_cam * RotationFromAngleAxis(w * h);
      v += (draw(sa) + a) * h;
      w += (draw(sw) + alpha) * h;
      if (ma > 0.0) a = decay * a + kick * draw(ma);
      if (mw > 0.0) alpha = decay * alpha + kick * draw(mw);
    }
  }
  return out;
}

// A docking approach (render/trajectory.h, what `dockbench render
// --trajectory` draws): from `from_m` to `to_m` in front of the station at
// `speed_m_s`, swaying, heaving and surging around it, yawing and pitching.
inline std::vector<TruthFrame> Approach(double fps, double from_m, double to_m,
                                        double speed_m_s) {
  render::DockingTrajectory d;
  d.fps = fps;
  d.from_m = from_m;
  d.to_m = to_m;
  d.speed_m_s = speed_m_s;
  std::vector<TruthFrame> out;
  for (const render::TimedPose& p : render::DockingApproach(d)) {
    TruthFrame x;
    x.time_s = p.time_s;
    x.R_station_cam = p.cam_from_station.rotation.transpose();
    x.p_station_cam_mm = -x.R_station_cam * p.cam_from_station.translation;
    out.push_back(x);
  }
  return out;
}

// The lights of `layout` the camera sees at `truth` (projected inside the
// image), each with noise of sigma_px; identified when `ids`.
inline track::TrackFrame Observe(const CameraModel& camera, const Layout& layout,
                                 const TruthFrame& truth, double sigma_px,
                                 std::mt19937_64& rng, bool ids) {
  std::normal_distribution<double> noise(0.0, sigma_px);
  track::TrackFrame frame;
  frame.time_s = truth.time_s;
  frame.ids_given = ids;
  const Rigid3d pose = truth.CamFromStation();
  for (const Landmark& l : layout.landmarks) {
    const auto px = Project(camera, pose * l.position_in_station_mm);
    if (!px || !camera.InImage(*px)) continue;
    track::TrackBlob b;
    const Eigen::Vector2d n{noise(rng), noise(rng)};
    b.pixel_px = *px + n;
    b.sigma_px = sigma_px;
    b.light_id = ids ? l.id : -1;
    frame.blobs.push_back(b);
  }
  return frame;
}

}  // namespace dockbench::track_sim

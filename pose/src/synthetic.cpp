#include "dockbench/pose/synthetic.h"

#include <cmath>

namespace dockbench {

Rigid3d MakeCamFromStation(const YawPitchRollDeg& angles,
                           const Eigen::Vector3d& t_cam_station_mm) {
  Rigid3d pose;
  pose.rotation = RotationFromYawPitchRoll(angles);
  pose.translation = t_cam_station_mm;
  return pose;
}

Rigid3d SampleDockingPose(const CameraModel& camera, const DockingPoseSampler& s,
                          std::mt19937_64* rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  YawPitchRollDeg angles;
  angles.yaw_deg = s.max_yaw_pitch_deg * unit(*rng);
  angles.pitch_deg = s.max_yaw_pitch_deg * unit(*rng);
  angles.roll_deg = s.max_roll_deg * unit(*rng);
  // Bearing of the station origin inside a fraction of the field of view.
  const double half_x = 0.5 * camera.width_px / camera.fx_px;
  const double half_y = 0.5 * camera.height_px / camera.fy_px;
  // One draw per statement: the order of a call's arguments is unspecified
  // (gcc and clang differ), and the same seed must give the same pose.
  const double x = s.field_fraction * half_x * unit(*rng);
  const double y = s.field_fraction * half_y * unit(*rng);
  const Eigen::Vector3d ray(x, y, 1.0);
  return MakeCamFromStation(angles, s.range_mm * ray.normalized());
}

std::optional<std::vector<Eigen::Vector2d>> ProjectPoints(
    const CameraModel& camera, const std::vector<Eigen::Vector3d>& P,
    const Rigid3d& pose) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(P.size());
  for (const auto& p : P) {
    const auto px = Project(camera, pose * p);
    if (!px) return std::nullopt;
    out.push_back(*px);
  }
  return out;
}

std::vector<Eigen::Vector2d> AddPixelNoise(const std::vector<Eigen::Vector2d>& pixels,
                                           double sigma_px, std::mt19937_64* rng) {
  std::normal_distribution<double> noise(0.0, sigma_px);
  std::vector<Eigen::Vector2d> out = pixels;
  if (sigma_px <= 0.0) return out;
  for (auto& p : out) {
    const double dx = noise(*rng);
    const double dy = noise(*rng);
    p += Eigen::Vector2d(dx, dy);
  }
  return out;
}

namespace {
std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
}  // namespace

std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t a, std::uint64_t b,
                         std::uint64_t c) {
  std::uint64_t h = SplitMix64(seed);
  h = SplitMix64(h ^ a);
  h = SplitMix64(h ^ b);
  return SplitMix64(h ^ c);
}

std::uint64_t SeedFromName(const char* name) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char* c = name; *c; ++c) {
    h ^= static_cast<unsigned char>(*c);
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace dockbench

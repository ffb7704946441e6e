// Synthetic ground truth for tests, benchmarks and studies: poses of the
// station in front of the camera and their (noisy) pixels. Deterministic for
// a given std::mt19937_64 state.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <random>
#include <vector>

#include "dockbench/pose/camera.h"
#include "dockbench/pose/euler.h"
#include "dockbench/pose/rigid3.h"

namespace dockbench {

// Station origin at t_cam_station_mm, orientation from yaw/pitch/roll.
Rigid3d MakeCamFromStation(const YawPitchRollDeg& angles,
                           const Eigen::Vector3d& t_cam_station_mm);

struct DockingPoseSampler {
  double range_mm = 5000.0;         // distance from the camera to the station origin
  double max_yaw_pitch_deg = 40.0;  // |yaw|, |pitch| uniform up to this
  double max_roll_deg = 180.0;      // |roll| uniform up to this
  // The station origin's bearing is uniform within this fraction of the half
  // field of view, so the whole station normally stays in the image.
  double field_fraction = 0.5;
};

// A random pose of the station in front of `camera` drawn from `sampler`.
Rigid3d SampleDockingPose(const CameraModel& camera, const DockingPoseSampler& sampler,
                          std::mt19937_64* rng);

// Pixels of all points, or nullopt if a point is behind the camera.
std::optional<std::vector<Eigen::Vector2d>> ProjectPoints(
    const CameraModel& camera, const std::vector<Eigen::Vector3d>& points_in_station_mm,
    const Rigid3d& cam_from_station);

// Adds independent N(0, sigma^2) to each pixel coordinate.
std::vector<Eigen::Vector2d> AddPixelNoise(const std::vector<Eigen::Vector2d>& pixels,
                                           double sigma_px, std::mt19937_64* rng);

// A seed derived from a name (FNV-1a), so tests get their own stream without the clock.
std::uint64_t SeedFromName(const char* name);

// A seed for one unit of work (a trial of a cell, of a case at a level, ...):
// SplitMix64 chained over the base seed and the indices. Work seeded this way
// gives the same numbers whatever the thread count or the order it runs in.
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0,
                         std::uint64_t c = 0);

}  // namespace dockbench

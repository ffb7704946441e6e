// A synthetic underwater image of a docking station's lights seen by a
// calibrated camera at a known pose, with what a test needs to score a
// detector against it (where each light's centre projects, whether it is
// visible). Deterministic for a seed.
//
// Image formation, per light (station frame of docs/frames.md; the lights
// face station -z):
//   - centre pixel: the light's centre through the full camera model;
//   - a uniformly bright disk of radius f * diameter / (2 Z) px (a resolved
//     LED dome: its surface brightness does not fall with range, only its
//     apparent size) through the optics' PSF (Gaussian, psf_sigma_px), then
//     integrated over each pixel as a sensor does (the PSF before the
//     pixels: a filter over sampled pixels keeps the sharp edge's aliasing,
//     which moves a centre with the pixel grid);
//   - surface brightness = power * emission(angle off the light's axis)
//     * exp(-c R) per channel (water.h), emission = cos(90 deg * angle /
//     half-angle) inside the half-angle, 0 outside;
//   - a forward-scatter halo: a Gaussian around the centre carrying
//     halo_fraction (+ the water's gain per metre) of the disk's flux, its
//     sigma growing with range;
// then a background with non-uniform illumination, an optional reflection
// of the station in a flat water surface and extra lamps, sensor noise
// (read + shot), the deformations of deform.h, and quantisation to 8 or
// 16 bits.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dockbench/pose/camera.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/rigid3.h"
#include "dockbench/render/deform.h"
#include "dockbench/render/water.h"

namespace dockbench::render {

// A horizontal water surface above the station, mirroring its lights.
struct WaterSurface {
  // Unit "up" in the station frame. The optical mounting of
  // groundtest/instruments.h has station y pointing down, hence -y.
  Eigen::Vector3d up_in_station = -Eigen::Vector3d::UnitY();
  double height_above_station_mm = 2000.0;  // along up_in_station from the station origin
  double reflectance = 0.7;                 // brightness of a reflection / of its light
  // Ripples: each reflected light is displaced by N(0, ripple_px^2) per axis.
  double ripple_px = 0.0;
};

// A lamp that is not part of the station (a "noisy luminary").
struct ExtraLamp {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double radius_px = 3.0;
  double brightness = 0.8;  // surface brightness, fraction of full scale
};

// A white structure in the station's plane (z = 0): a ring about the
// station's axis between two radii, as the funnel's rim beside a real
// station's lights. None while outer_radius_mm is 0.
struct RimStructure {
  double inner_radius_mm = 0.0;
  double outer_radius_mm = 0.0;
  double brightness = 0.95;  // every channel, fraction of full scale
};

struct RenderOptions {
  int bit_depth = 8;   // 8 or 16
  bool colour = true;  // BGR, else one gray channel
  WaterType water = *WaterTypeByName("clear");
  // For lights whose layout entry leaves them unset.
  double default_diameter_mm = 50.0;
  double default_emission_half_angle_deg = 70.0;
  std::string default_colour = "blue";  // see NominalLightColourBgr
  double power = 1.5;  // surface brightness at the source, fraction of full scale
  double halo_fraction = 0.15;
  double halo_sigma_factor = 1.0;  // halo sigma = factor * max(radius, 1 px) + scatter
  double psf_sigma_px = 0.6;
  double background = 0.04;  // fraction of full scale
  double background_gradient =
      0.04;                   // top-to-bottom and radial variation of the background
  double read_noise = 0.004;  // sigma, fraction of full scale
  double shot_noise = 0.01;   // sigma at full scale, scales with sqrt(signal)
  std::optional<WaterSurface> surface;
  std::vector<ExtraLamp> lamps;
  int random_lamps =
      0;  // this many lamps at seeded random places, sizes and brightnesses
  ImageDeformation deformation;
  std::uint64_t seed = 1;
  // Per pixel and axis, where a disk's image varies (its edge through the
  // PSF; without one, its sharp edge's coverage).
  int supersample = 4;
  RimStructure rim;
  // A real sensor saturates every channel in an LED's core (blooming,
  // cross-talk: the pool footage's blue LEDs have white cores). Light above
  // full scale in a channel spills this fraction of its excess into the
  // other two: 0 (the default, every render so far) keeps a pure colour.
  double saturation_spill = 0.0;

  bool Validate(std::string* error) const;
};

struct RenderedLight {
  int id = 0;
  bool in_front = false;                            // Z > 0 in the camera frame
  bool in_image = false;                            // centre pixel inside the image
  bool emitting_towards_camera = false;             // inside the emission half-angle
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // projected centre (distorted)
  double radius_px = 0.0;
  double range_mm = 0.0;
  double peak = 0.0;  // surface brightness after attenuation (max channel)
  bool visible() const { return in_front && in_image && emitting_towards_camera; }
};

struct RenderedFrame {
  cv::Mat image;                      // CV_8U or CV_16U, 1 or 3 channels
  std::vector<RenderedLight> lights;  // in layout order
  std::vector<RenderedLight>
      reflections;               // mirror images, in layout order (empty without surface)
  std::vector<ExtraLamp> lamps;  // every extra lamp drawn, random ones included
};

// The camera must be valid and the layout non-empty (checked: an invalid
// input gives an empty image and *error set).
RenderedFrame RenderStation(const CameraModel& camera, const Layout& layout,
                            const Rigid3d& cam_from_station, const RenderOptions& options,
                            std::string* error = nullptr);

// Emission colour (B, G, R), largest channel 1, of a light colour name:
// blue, green, red, cyan, white; white for any other name.
Eigen::Vector3d NominalLightColourBgr(const std::string& colour);

// Any two visible lights closer than their radii plus min_gap_px: a
// detector cannot be expected to separate them.
bool LightsSeparable(const std::vector<RenderedLight>& lights, double min_gap_px = 2.0);

}  // namespace dockbench::render

// The approach envelope a layout is checked over (docs/layout.md has the
// file format): a grid of vehicle positions around the station, how the
// camera points, the noise, the water and the light detection, and the
// requirements the layout must meet.
#pragma once

#include <algorithm>
#include <climits>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace dockbench::layout {

struct WaterType {
  std::string name;
  double attenuation_per_m = 0.0;  // Beer-Lambert coefficient c: E ~ exp(-c d) / d^2
};

struct Requirement {
  double min_range_m = 0.0;  // applies to every cell with
  double range_m = 0.0;      //   min_range_m <= distance <= range_m
  double max_position_error_mm = 0.0;
  double max_rotation_error_deg = 0.0;
  double confidence = 0.95;  // quantile of the per-cell Monte-Carlo errors
};

struct Envelope {
  std::vector<double> distances_m;  // camera to station centre
  std::vector<double>
      bearings_deg;  // vehicle azimuth about the station's vertical (y) axis
  std::vector<double> elevations_deg;  // vehicle above (+) / below the station's axis
  double pointing_jitter_deg = 0.0;  // 1-sigma of the camera's aim off the station centre
  double pixel_sigma_px = 1.0;
  int trials_per_cell = 200;
  std::uint64_t seed = 1;
  std::optional<double> attitude_prior_sigma_deg;
  std::vector<WaterType> water;           // the first one is used for the cells
  double light_relative_intensity = 1.0;  // on-axis intensity, relative units
  double light_diameter_mm = 30.0;        // emitting area seen as a blob
  double emission_half_angle_deg = 60.0;  // default when a landmark gives none
  double min_blob_px = 2.0;               // blur floor of a blob's diameter
  double detection_threshold = 1e-3;      // irradiance in the same relative units
  std::vector<Requirement> requirements;

  int NumCells() const {  // at most kMaxEnvelopeCells once CheckSize passed
    return static_cast<int>(std::min<std::uint64_t>(
        std::uint64_t(distances_m.size()) * bearings_deg.size() * elevations_deg.size(),
        std::uint64_t(INT32_MAX)));
  }
  // The bounds below on cells and on cells x trials, for the file and for a
  // --trials given on the command line alike; false and *error naming the field.
  bool CheckSize(std::string* error) const;
};

// The largest envelope checked: 100,000 cells (each axis may have up to
// 1000 values, the product is bounded too) and 1e8 solver trials in all
// (about an hour on two cores).
constexpr std::int64_t kMaxEnvelopeCells = 100000;
constexpr std::int64_t kMaxEnvelopeTrials = 100000000;

std::optional<Envelope> ReadEnvelopeFile(const std::string& path, std::string* error);
std::optional<Envelope> ParseEnvelopeYaml(const std::string& text,
                                          const std::string& source, std::string* error);

}  // namespace dockbench::layout

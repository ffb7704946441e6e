// Water types for the renderer: Beer-Lambert attenuation per colour channel
// and the growth of the forward-scatter halo with range.
//
// The coefficients are stated choices in the range of Jerlov's oceanic and
// coastal water types for LED wavelengths (blue ~470 nm, green ~530 nm, red
// ~620 nm), not measurements; a study that needs a particular water gives
// its own coefficients.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

namespace dockbench::render {

struct WaterType {
  std::string name;
  // Beer-Lambert coefficient c per channel in (B, G, R) order, 1/m:
  // radiance after a path of R m is exp(-c R) of the radiance at the source.
  Eigen::Vector3d attenuation_per_m_bgr = Eigen::Vector3d::Zero();
  // Forward scatter: the halo's sigma grows by this many milliradians per
  // metre of path, and its share of the light's flux by halo_gain_per_m.
  double scatter_mrad_per_m = 0.0;
  double halo_gain_per_m = 0.0;
};

// "air" (no attenuation), "clear" (Jerlov I-II), "coastal" (Jerlov 1C-3C),
// "turbid" (harbour water); nullopt for any other name.
std::optional<WaterType> WaterTypeByName(const std::string& name);
// The names WaterTypeByName knows, comma separated (for messages).
const char* WaterTypeNames();

}  // namespace dockbench::render

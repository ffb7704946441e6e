#include "dockbench/render/water.h"

namespace dockbench::render {

std::optional<WaterType> WaterTypeByName(const std::string& name) {
  WaterType w;
  w.name = name;
  if (name == "air") return w;
  if (name == "clear") {
    w.attenuation_per_m_bgr = Eigen::Vector3d(0.05, 0.08, 0.35);
    w.scatter_mrad_per_m = 0.3;
    w.halo_gain_per_m = 0.01;
    return w;
  }
  if (name == "coastal") {
    w.attenuation_per_m_bgr = Eigen::Vector3d(0.25, 0.18, 0.45);
    w.scatter_mrad_per_m = 1.0;
    w.halo_gain_per_m = 0.04;
    return w;
  }
  if (name == "turbid") {
    w.attenuation_per_m_bgr = Eigen::Vector3d(0.8, 0.6, 0.9);
    w.scatter_mrad_per_m = 3.0;
    w.halo_gain_per_m = 0.12;
    return w;
  }
  return std::nullopt;
}

const char* WaterTypeNames() { return "air, clear, coastal, turbid"; }

}  // namespace dockbench::render

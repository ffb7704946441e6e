// Layout files (pose/layout.h's Layout).
// File format (YAML):
//   name: paper-station
//   landmarks:
//     - id: 0
//       position_mm: [600, 0, 0]
//       colour: blue        # optional attribute
//       group: rim          # optional attribute
//       emission_half_angle_deg: 60   # optional
//       diameter_mm: 40      # optional: size of the light's emitting area
#pragma once

#include <optional>
#include <string>

#include "dockbench/pose/layout.h"

namespace dockbench::io {

std::optional<Layout> ReadLayoutFile(const std::string& path, std::string* error);
std::optional<Layout> ParseLayoutYaml(const std::string& text,
                                      const std::string& source_name, std::string* error);
std::string LayoutToYaml(const Layout& layout);

}  // namespace dockbench::io

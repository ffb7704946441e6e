#include "dockbench/io/layout_io.h"

#include <cmath>
#include <set>
#include <sstream>

#include "dockbench/io/file_util.h"
#include "dockbench/io/yaml_fields.h"

namespace dockbench::io {
namespace {
// A coordinate beyond 10 km is a unit mistake, not a station.
constexpr double kMaxCoordinateMm = 1e7;
}  // namespace

std::optional<Layout> ParseLayoutYaml(const std::string& text,
                                      const std::string& source_name,
                                      std::string* error) {
  using yaml_util::FieldError;
  return yaml_util::ParseReporting(source_name, error, [&]() {
    const YAML::Node root = yaml_util::LoadYaml(text);
    if (!root.IsMap()) throw FieldError{"(root)", "expected a mapping with 'landmarks'"};
    yaml_util::RejectUnknownKeys(root, {"name", "landmarks"}, "");
    Layout layout;
    if (root["name"].IsDefined() && !root["name"].IsNull())
      layout.name = yaml_util::AsString(root["name"], "name");
    const YAML::Node list = yaml_util::Required(root, "landmarks", "");
    if (!list.IsSequence()) throw FieldError{"landmarks", "expected a list"};
    if (list.size() > kMaxLandmarks)
      throw FieldError{"landmarks",
                       std::to_string(list.size()) + " landmarks, more than the " +
                           std::to_string(kMaxLandmarks) + " a layout may have"};
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string field = "landmarks[" + std::to_string(i) + "]";
      const YAML::Node item = list[i];
      if (!item.IsMap()) throw FieldError{field, "expected a mapping"};
      yaml_util::RejectUnknownKeys(item,
                                   {"id", "position_mm", "colour", "group",
                                    "emission_half_angle_deg", "diameter_mm"},
                                   field);
      Landmark l;
      l.id = yaml_util::AsInt(yaml_util::Required(item, "id", field), field + ".id");
      const auto p = yaml_util::AsFiniteList(
          yaml_util::Required(item, "position_mm", field), field + ".position_mm");
      if (p.size() != 3) throw FieldError{field + ".position_mm", "expected [x, y, z]"};
      for (double v : p)
        if (std::abs(v) > kMaxCoordinateMm)
          throw FieldError{field + ".position_mm",
                           "coordinates beyond 10 km are not a docking station"};
      l.position_in_station_mm = Eigen::Vector3d(p[0], p[1], p[2]);
      if (item["colour"].IsDefined() && !item["colour"].IsNull())
        l.colour = yaml_util::AsString(item["colour"], field + ".colour");
      if (item["group"].IsDefined() && !item["group"].IsNull())
        l.group = yaml_util::AsString(item["group"], field + ".group");
      if (item["emission_half_angle_deg"].IsDefined() &&
          !item["emission_half_angle_deg"].IsNull()) {
        l.emission_half_angle_deg = yaml_util::AsFinite(
            item["emission_half_angle_deg"], field + ".emission_half_angle_deg");
        if (!(l.emission_half_angle_deg > 0.0 && l.emission_half_angle_deg <= 180.0))
          throw FieldError{field + ".emission_half_angle_deg", "must be in (0, 180]"};
      }
      if (yaml_util::HasValue(item, "diameter_mm")) {
        l.diameter_mm = yaml_util::AsFinite(item["diameter_mm"], field + ".diameter_mm");
        if (!(l.diameter_mm > 0.0 && l.diameter_mm <= 5000.0))
          throw FieldError{field + ".diameter_mm", "must be in (0, 5000] mm"};
      }
      layout.landmarks.push_back(l);
    }
    std::string why;
    // Validate's message names its own field ("landmarks: ...").
    if (!layout.Validate(&why)) throw FieldError{"", why};
    return layout;
  });
}

std::optional<Layout> ReadLayoutFile(const std::string& path, std::string* error) {
  // yaml-cpp holds about 90 times its text in nodes: 1 MiB is several times
  // what kMaxLandmarks lights with every field take, and bounds the memory.
  constexpr std::uint64_t kMaxLayoutFileBytes = 1ull << 20;
  const auto text = ReadTextFile(path, error, kMaxLayoutFileBytes);
  if (!text) return std::nullopt;
  return ParseLayoutYaml(*text, path, error);
}

std::string LayoutToYaml(const Layout& layout) {
  // yaml-cpp's emitter quotes what needs quoting (a colour like "a: b" or one
  // with a newline broke a hand-written writer; found by fuzz_layout) and 17
  // digits make the positions round-trip exactly.
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap << YAML::Key << "name" << YAML::Value
      << (layout.name.empty() ? std::string("layout") : layout.name);
  out << YAML::Key << "landmarks" << YAML::Value << YAML::BeginSeq;
  for (const auto& l : layout.landmarks) {
    const auto& p = l.position_in_station_mm;
    out << YAML::BeginMap << YAML::Key << "id" << YAML::Value << l.id;
    out << YAML::Key << "position_mm" << YAML::Value << YAML::Flow << YAML::BeginSeq
        << p.x() << p.y() << p.z() << YAML::EndSeq;
    if (!l.colour.empty()) out << YAML::Key << "colour" << YAML::Value << l.colour;
    if (!l.group.empty()) out << YAML::Key << "group" << YAML::Value << l.group;
    if (l.emission_half_angle_deg > 0.0)
      out << YAML::Key << "emission_half_angle_deg" << YAML::Value
          << l.emission_half_angle_deg;
    if (l.diameter_mm > 0.0)
      out << YAML::Key << "diameter_mm" << YAML::Value << l.diameter_mm;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace dockbench::io

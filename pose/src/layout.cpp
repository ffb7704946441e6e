#include "dockbench/pose/layout.h"

#include <Eigen/SVD>
#include <cmath>
#include <set>
#include <sstream>

#include "dockbench/pose/file_util.h"
#include "dockbench/pose/yaml_fields.h"

namespace dockbench {
namespace {
constexpr double kMaxCoordinateMm = 1e7;
}  // namespace

int Layout::IndexOf(int id) const {
  for (std::size_t i = 0; i < landmarks.size(); ++i)
    if (landmarks[i].id == id) return static_cast<int>(i);
  return -1;
}

std::vector<Eigen::Vector3d> Layout::Positions() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(landmarks.size());
  for (const auto& l : landmarks) out.push_back(l.position_in_station_mm);
  return out;
}

bool Layout::Validate(std::string* error, double min_separation_mm) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (landmarks.size() < 4)
    return fail("landmarks: a pose needs at least 4 landmarks, layout has " +
                std::to_string(landmarks.size()));
  std::set<int> ids;
  for (const auto& l : landmarks) {
    if (!ids.insert(l.id).second)
      return fail("landmarks: duplicate id " + std::to_string(l.id));
    if (!l.position_in_station_mm.allFinite())
      return fail("landmarks[id " + std::to_string(l.id) +
                  "].position_mm: must be finite");
  }
  for (std::size_t i = 0; i < landmarks.size(); ++i)
    for (std::size_t j = i + 1; j < landmarks.size(); ++j)
      if ((landmarks[i].position_in_station_mm - landmarks[j].position_in_station_mm)
              .norm() <= min_separation_mm)
        return fail("landmarks: ids " + std::to_string(landmarks[i].id) + " and " +
                    std::to_string(landmarks[j].id) + " coincide");
  // Collinear: the second principal direction carries no spread.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& l : landmarks) mean += l.position_in_station_mm;
  mean /= static_cast<double>(landmarks.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& l : landmarks) {
    const Eigen::Vector3d d = l.position_in_station_mm - mean;
    scatter += d * d.transpose();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(scatter);
  const auto s = svd.singularValues();
  if (!(s(1) > 1e-12 * s(0))) return fail("landmarks: all landmarks lie on one line");
  return true;
}

Layout MakeRingLayout(int n, double radius_mm, double start_angle_deg) {
  Layout layout;
  layout.name = "ring-" + std::to_string(n);
  for (int k = 0; k < n; ++k) {
    const double a = (start_angle_deg + 360.0 * k / n) * M_PI / 180.0;
    Landmark l;
    l.id = k;
    l.position_in_station_mm =
        Eigen::Vector3d(radius_mm * std::cos(a), radius_mm * std::sin(a), 0.0);
    layout.landmarks.push_back(l);
  }
  return layout;
}

Layout MakePaperStationLayout() {
  Layout layout = MakeRingLayout(8, 600.0, 0.0);
  layout.name = "paper-station";
  for (auto& l : layout.landmarks) l.colour = "blue";
  return layout;
}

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
  const auto text = ReadTextFile(path, error);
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

LayoutPlane FitLayoutPlane(const std::vector<Eigen::Vector3d>& points_mm,
                           double tolerance_mm) {
  LayoutPlane plane;
  if (points_mm.empty()) return plane;
  for (const auto& p : points_mm) plane.centroid_mm += p;
  plane.centroid_mm /= static_cast<double>(points_mm.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : points_mm) {
    const Eigen::Vector3d d = p - plane.centroid_mm;
    scatter += d * d.transpose();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(scatter, Eigen::ComputeFullU);
  plane.normal = svd.matrixU().col(2);
  for (const auto& p : points_mm)
    plane.max_distance_mm = std::max(plane.max_distance_mm,
                                     std::abs(plane.normal.dot(p - plane.centroid_mm)));
  plane.planar = plane.max_distance_mm <= tolerance_mm;
  return plane;
}

}  // namespace dockbench

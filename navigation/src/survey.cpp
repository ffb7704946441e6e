#include "dockbench/navigation/survey.h"

#include <GeographicLib/LocalCartesian.hpp>

#include "dockbench/io/file_util.h"
#include "dockbench/io/yaml_fields.h"

namespace dockbench::navigation {

NavigationFix CameraNavigationFix(const StationSurvey& s,
                                  const Eigen::Vector3d& camera_in_station_mm) {
  const Eigen::Matrix3d ned_from_station = NedFromOpticalMounting(s.attitude);
  NavigationFix fix;
  fix.ned_from_station_m = ned_from_station * camera_in_station_mm * 1e-3;
  const GeographicLib::LocalCartesian local(s.latitude_deg, s.longitude_deg, -s.depth_m);
  double lat, lon, h;
  local.Reverse(fix.ned_from_station_m.y(), fix.ned_from_station_m.x(),
                -fix.ned_from_station_m.z(), lat, lon, h);
  fix.latitude_deg = lat;
  fix.longitude_deg = lon;
  fix.depth_m = -h;
  return fix;
}

std::optional<StationSurvey> ParseStationSurveyYaml(const std::string& text,
                                                    const std::string& source,
                                                    std::string* error) {
  using io::yaml_util::FieldError;
  return io::yaml_util::ParseReporting(source, error, [&]() {
    const YAML::Node root = io::yaml_util::LoadYaml(text);
    if (!root.IsMap()) throw FieldError{"(root)", "expected a mapping"};
    io::yaml_util::RejectUnknownKeys(root,
                                     {"latitude_deg", "longitude_deg", "depth_m",
                                      "heading_deg", "pitch_deg", "roll_deg"},
                                     "");
    StationSurvey s;
    s.latitude_deg = io::yaml_util::AsFinite(
        io::yaml_util::Required(root, "latitude_deg", ""), "latitude_deg");
    if (std::abs(s.latitude_deg) > 90.0)
      throw FieldError{"latitude_deg", "must be in [-90, 90]"};
    s.longitude_deg = io::yaml_util::AsFinite(
        io::yaml_util::Required(root, "longitude_deg", ""), "longitude_deg");
    if (std::abs(s.longitude_deg) > 180.0)
      throw FieldError{"longitude_deg", "must be in [-180, 180]"};
    s.depth_m =
        io::yaml_util::AsFinite(io::yaml_util::Required(root, "depth_m", ""), "depth_m");
    if (s.depth_m < -100.0 || s.depth_m > 11000.0)
      throw FieldError{"depth_m", "must be in [-100, 11000] m"};
    s.attitude.heading_deg = io::yaml_util::AsFinite(
        io::yaml_util::Required(root, "heading_deg", ""), "heading_deg");
    if (io::yaml_util::HasValue(root, "pitch_deg"))
      s.attitude.pitch_deg = io::yaml_util::AsFinite(root["pitch_deg"], "pitch_deg");
    if (io::yaml_util::HasValue(root, "roll_deg"))
      s.attitude.roll_deg = io::yaml_util::AsFinite(root["roll_deg"], "roll_deg");
    for (double a : {s.attitude.heading_deg, s.attitude.pitch_deg, s.attitude.roll_deg})
      if (std::abs(a) > 360.0)
        throw FieldError{"heading_deg/pitch_deg/roll_deg", "must be within +-360 deg"};
    return s;
  });
}

std::optional<StationSurvey> ReadStationSurveyFile(const std::string& path,
                                                   std::string* error) {
  const auto text = io::ReadTextFile(path, error);
  if (!text) return std::nullopt;
  return ParseStationSurveyYaml(*text, path, error);
}

}  // namespace dockbench::navigation

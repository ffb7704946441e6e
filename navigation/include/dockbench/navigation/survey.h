// Where the station is: its surveyed geodetic position and attitude, and the
// navigation fix of a camera whose position in the station frame is known
// (what `dockbench pose --survey` reports for a vehicle's navigation filter).
//
// File format (YAML):
//   latitude_deg: 36.0612
//   longitude_deg: 120.3219
//   depth_m: 12.5            # of the station origin, positive down
//   heading_deg: 270         # station compass, ned-zyx, optical mounting
//   pitch_deg: 0             # optional
//   roll_deg: 0              # optional
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "dockbench/navigation/instruments.h"

namespace dockbench::navigation {

struct StationSurvey {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double depth_m = 0.0;
  CompassReading attitude;  // of the station frame (instruments.h conventions)
};

struct NavigationFix {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double depth_m = 0.0;
  Eigen::Vector3d ned_from_station_m =
      Eigen::Vector3d::Zero();  // north, east, down offsets
};

// GeographicLib::LocalCartesian at the station; depth = -ellipsoidal height
// of the local frame (the offsets are metres, so the datum's height is moot).
NavigationFix CameraNavigationFix(const StationSurvey& survey,
                                  const Eigen::Vector3d& camera_in_station_mm);

std::optional<StationSurvey> ParseStationSurveyYaml(const std::string& text,
                                                    const std::string& source_name,
                                                    std::string* error);
std::optional<StationSurvey> ReadStationSurveyFile(const std::string& path,
                                                   std::string* error);

}  // namespace dockbench::navigation

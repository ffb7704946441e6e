#include "dockbench/navigation/instruments.h"

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>

namespace dockbench::navigation {
namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

// Columns: the optical frame's x, y, z in compass-body coordinates
// (x = body right, y = body down, z = body forward).
Eigen::Matrix3d BodyFromOptical() {
  Eigen::Matrix3d m;
  m << 0, 0, 1,  //
      1, 0, 0,   //
      0, 1, 0;
  return m;
}

}  // namespace

bool IsSupportedCompassConvention(const std::string& name) { return name == "ned-zyx"; }
bool IsSupportedMounting(const std::string& name) { return name == "optical"; }

Eigen::Matrix3d NedFromCompassBody(const CompassReading& r) {
  return (Eigen::AngleAxisd(r.heading_deg * kRadPerDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(r.pitch_deg * kRadPerDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r.roll_deg * kRadPerDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Matrix3d NedFromOpticalMounting(const CompassReading& reading) {
  return NedFromCompassBody(reading) * BodyFromOptical();
}

Eigen::Matrix3d CamFromStationRotation(const CompassReading& camera_compass,
                                       const CompassReading& station_compass) {
  const Eigen::Matrix3d ned_from_cam = NedFromOpticalMounting(camera_compass);
  const Eigen::Matrix3d ned_from_station = NedFromOpticalMounting(station_compass);
  return ned_from_cam.transpose() * ned_from_station;
}

Eigen::Vector3d StationInCameraMm(const GeodeticPosition& camera,
                                  const GeodeticPosition& station,
                                  const CompassReading& camera_compass) {
  const GeographicLib::LocalCartesian local(station.latitude_deg, station.longitude_deg,
                                            station.height_m);
  double east, north, up;
  local.Forward(camera.latitude_deg, camera.longitude_deg, camera.height_m, east, north,
                up);
  const Eigen::Vector3d camera_in_ned_m(north, east, -up);
  const Eigen::Matrix3d ned_from_cam = NedFromOpticalMounting(camera_compass);
  return ned_from_cam.transpose() * (-camera_in_ned_m) * 1000.0;
}

}  // namespace dockbench::navigation

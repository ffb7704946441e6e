// Ground truth from instrument readings: an electronic compass on the camera
// rig and one on the station, and geodetic positions of both.
//
// Supported compass convention: "ned-zyx" — heading, pitch, roll of the
// compass body (x forward, y right, z down) in the local north-east-down
// frame, R_ned_body = Rz(heading) * Ry(pitch) * Rx(roll); heading clockwise
// from north, pitch nose up, roll right side down, degrees.
//
// Supported mounting: "optical" — the compass body's forward, right and down
// axes are the optical frame's z, x and y. On the camera rig that is the
// camera frame; on the station it is the station frame of docs/frames.md
// (forward = station z, into the dock; right = station x; down = station y).
//
// Positions: latitude, longitude (deg) and ellipsoidal height (m) on WGS84,
// turned into a local frame at the station by GeographicLib::LocalCartesian.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "dockbench/pose/euler.h"
#include "dockbench/pose/rigid3.h"

namespace dockbench::navigation {

struct CompassReading {
  double heading_deg = 0.0;
  double pitch_deg = 0.0;
  double roll_deg = 0.0;
};

struct GeodeticPosition {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_m = 0.0;
};

// True when the names are supported ("ned-zyx", "optical").
bool IsSupportedCompassConvention(const std::string& name);
bool IsSupportedMounting(const std::string& name);

// R_ned_body of a compass reading (ned-zyx).
Eigen::Matrix3d NedFromCompassBody(const CompassReading& reading);

// R_ned_optical of a compass with the optical mounting: the rotation into
// NED of the camera frame (camera compass) or the station frame (station
// compass).
Eigen::Matrix3d NedFromOpticalMounting(const CompassReading& reading);

// R_cam_station from the two compasses (both ned-zyx, optical mounting).
Eigen::Matrix3d CamFromStationRotation(const CompassReading& camera_compass,
                                       const CompassReading& station_compass);

// t_cam_station_mm: the station origin in the camera frame, from both
// geodetic positions and the camera compass.
Eigen::Vector3d StationInCameraMm(const GeodeticPosition& camera,
                                  const GeodeticPosition& station,
                                  const CompassReading& camera_compass);

}  // namespace dockbench::navigation

#include "dockbench/navigation/instruments.h"

#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>

#include "dockbench/pose/euler.h"

namespace dockbench::navigation {
namespace {

const GeodeticPosition kStation{38.9, 121.6, -2.0};  // a pool near the paper's lab

// Camera `north_m` north and `east_m` east of the station, `up_m` above it.
GeodeticPosition Offset(double north_m, double east_m, double up_m) {
  const GeographicLib::LocalCartesian local(kStation.latitude_deg, kStation.longitude_deg,
                                            kStation.height_m);
  GeodeticPosition g;
  local.Reverse(east_m, north_m, up_m, g.latitude_deg, g.longitude_deg, g.height_m);
  return g;
}

TEST(Instruments, LevelCameraLookingNorthAtStationFacingNorth) {
  const CompassReading cam{0, 0, 0}, station{0, 0, 0};
  EXPECT_TRUE(CamFromStationRotation(cam, station).isIdentity(1e-12));
  // Camera 5 m south of the station: the station is 5 m straight ahead.
  const Eigen::Vector3d t = StationInCameraMm(Offset(-5, 0, 0), kStation, cam);
  EXPECT_NEAR(t.x(), 0.0, 1e-3);
  EXPECT_NEAR(t.y(), 0.0, 1e-3);
  EXPECT_NEAR(t.z(), 5000.0, 1e-3);
}

TEST(Instruments, HandComputedOffsets) {
  // Camera heading east, 4 m west of, 0.5 m above and 0.3 m north of the
  // station: the station is 4 m ahead, 0.5 m below (+y, image down) and
  // 0.3 m to the south, which is the camera's right (+x).
  const CompassReading cam{90, 0, 0};
  const Eigen::Vector3d t = StationInCameraMm(Offset(0.3, -4, 0.5), kStation, cam);
  EXPECT_NEAR(t.z(), 4000.0, 1e-2);
  EXPECT_NEAR(t.y(), 500.0, 1e-2);
  EXPECT_NEAR(t.x(), 300.0, 1e-2);
  // A direct latitude offset, computed by hand on the WGS84 meridian:
  // M = a (1 - e^2) / (1 - e^2 sin^2 phi)^1.5 metres per radian.
  const double a = 6378137.0, f = 1 / 298.257223563, e2 = f * (2 - f);
  const double phi = kStation.latitude_deg * M_PI / 180;
  const double M = a * (1 - e2) / std::pow(1 - e2 * std::sin(phi) * std::sin(phi), 1.5);
  GeodeticPosition south = kStation;
  south.latitude_deg -= 10.0 / M * 180 / M_PI;  // 10 m south
  const Eigen::Vector3d t2 = StationInCameraMm(south, kStation, CompassReading{0, 0, 0});
  EXPECT_NEAR(t2.z(), 10000.0, 1.0);
}

TEST(Instruments, StationHeadingIsYaw) {
  // Station turned 30 deg clockwise (towards east) seen by a camera looking
  // north: its axis turns towards the camera's +x, which is positive yaw.
  const Eigen::Matrix3d R = CamFromStationRotation({0, 0, 0}, {30, 0, 0});
  const YawPitchRollDeg ypr = YawPitchRollFromRotation(R);
  EXPECT_NEAR(ypr.yaw_deg, 30.0, 1e-9);
  EXPECT_NEAR(ypr.pitch_deg, 0.0, 1e-9);
  EXPECT_NEAR(ypr.roll_deg, 0.0, 1e-9);
  // Camera turned 30 deg the same way: relative yaw cancels.
  EXPECT_TRUE(CamFromStationRotation({30, 0, 0}, {30, 0, 0}).isIdentity(1e-12));
}

TEST(Instruments, PitchAndRollSigns) {
  // Station nose up 10 deg: its axis points up, i.e. towards the camera's -y:
  // positive pitch in docs/frames.md.
  EXPECT_NEAR(
      YawPitchRollFromRotation(CamFromStationRotation({0, 0, 0}, {0, 10, 0})).pitch_deg,
      10.0, 1e-9);
  // Station rolled right side down 5 deg: about its own axis, positive roll
  // takes station +x (right) towards +y (down).
  EXPECT_NEAR(
      YawPitchRollFromRotation(CamFromStationRotation({0, 0, 0}, {0, 0, 5})).roll_deg,
      5.0, 1e-9);
}

TEST(Instruments, ConventionNames) {
  EXPECT_TRUE(IsSupportedCompassConvention("ned-zyx"));
  EXPECT_FALSE(IsSupportedCompassConvention("enu"));
  EXPECT_TRUE(IsSupportedMounting("optical"));
  EXPECT_FALSE(IsSupportedMounting("sideways"));
}

}  // namespace
}  // namespace dockbench::navigation

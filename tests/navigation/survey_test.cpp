// Station surveys (navigation/survey.h): the file's fields and their checks,
// and a posed camera's navigation fix against offsets worked by hand.
#include "dockbench/navigation/survey.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace dockbench::navigation {
namespace {

constexpr double kMetresPerDegreeLatitude = 111000.0;  // near 39 deg, within 0.2 %

StationSurvey Survey(double heading_deg) {
  StationSurvey s;
  s.latitude_deg = 38.9;
  s.longitude_deg = 121.6;
  s.depth_m = 12.5;
  s.attitude.heading_deg = heading_deg;
  return s;
}

TEST(Survey, AFileGivesEveryFieldAndPitchAndRollDefaultToLevel) {
  std::string error;
  const auto s = ParseStationSurveyYaml(
      "latitude_deg: 36.06\nlongitude_deg: -120.32\ndepth_m: 12.5\nheading_deg: 270\n",
      "survey.yaml", &error);
  ASSERT_TRUE(s) << error;
  EXPECT_DOUBLE_EQ(s->latitude_deg, 36.06);
  EXPECT_DOUBLE_EQ(s->longitude_deg, -120.32);
  EXPECT_DOUBLE_EQ(s->depth_m, 12.5);
  EXPECT_DOUBLE_EQ(s->attitude.heading_deg, 270.0);
  EXPECT_DOUBLE_EQ(s->attitude.pitch_deg, 0.0);
  EXPECT_DOUBLE_EQ(s->attitude.roll_deg, 0.0);
}

TEST(Survey, EachBadFieldIsRefusedByNameAndFile) {
  const std::string good =
      "latitude_deg: 36.06\nlongitude_deg: 120.32\ndepth_m: 12.5\nheading_deg: 90\n";
  struct Case {
    std::string text, field;
  };
  const Case cases[] = {
      {"longitude_deg: 120.32\ndepth_m: 12.5\nheading_deg: 90\n", "latitude_deg"},
      {"latitude_deg: 95\nlongitude_deg: 120.32\ndepth_m: 12.5\nheading_deg: 90\n",
       "latitude_deg"},
      {"latitude_deg: 36\nlongitude_deg: .nan\ndepth_m: 12.5\nheading_deg: 90\n",
       "longitude_deg"},
      {"latitude_deg: 36\nlongitude_deg: 190\ndepth_m: 12.5\nheading_deg: 90\n",
       "longitude_deg"},
      {"latitude_deg: 36\nlongitude_deg: 120\ndepth_m: 20000\nheading_deg: 90\n",
       "depth_m"},
      {"latitude_deg: 36\nlongitude_deg: 120\ndepth_m: 12.5\n", "heading_deg"},
      {good + "pitch_deg: abc\n", "pitch_deg"},
      {good + "roll_deg: 400\n", "roll_deg"},
      {good + "headng_deg: 3\n", "headng_deg"},
      {"- 1\n- 2\n", "(root)"},
  };
  for (const Case& c : cases) {
    std::string error;
    EXPECT_FALSE(ParseStationSurveyYaml(c.text, "survey.yaml", &error)) << c.text;
    EXPECT_NE(error.find("survey.yaml"), std::string::npos) << error;
    EXPECT_NE(error.find(c.field), std::string::npos) << c.field << ": " << error;
  }
  std::string error;
  EXPECT_FALSE(ReadStationSurveyFile("/nonexistent/survey.yaml", &error));
  EXPECT_NE(error.find("/nonexistent/survey.yaml"), std::string::npos) << error;
}

// The station's frame is a compass's in optical mounting: z along the
// heading, x to its right, y down. A camera 10 m in front of the station's
// face (station z = -10 m: the camera looks along +z at it) is 10 m against
// the heading.
TEST(Survey, TheFixIsTheCamerasOffsetTurnedByTheStationsHeading) {
  const Eigen::Vector3d in_front(0.0, 0.0, -10000.0);
  const NavigationFix north = CameraNavigationFix(Survey(0.0), in_front);
  EXPECT_NEAR(north.ned_from_station_m.x(), -10.0, 1e-9);  // south of it
  EXPECT_NEAR(north.ned_from_station_m.y(), 0.0, 1e-9);
  EXPECT_NEAR(north.ned_from_station_m.z(), 0.0, 1e-9);
  EXPECT_NEAR(north.latitude_deg, 38.9 - 10.0 / kMetresPerDegreeLatitude, 2e-7);
  EXPECT_NEAR(north.longitude_deg, 121.6, 1e-9);
  EXPECT_NEAR(north.depth_m, 12.5, 1e-4);  // 10 m along the surface: 8 mm of curvature

  const NavigationFix east = CameraNavigationFix(Survey(90.0), in_front);
  EXPECT_NEAR(east.ned_from_station_m.x(), 0.0, 1e-9);
  EXPECT_NEAR(east.ned_from_station_m.y(), -10.0, 1e-9);  // west of it
  EXPECT_LT(east.longitude_deg, 121.6);
  EXPECT_NEAR(east.latitude_deg, 38.9, 1e-6);

  // 2 m below the station (its y is down) and 3 m to its right (x): deeper
  // by 2 m, and east when it faces north.
  const NavigationFix below = CameraNavigationFix(Survey(0.0), {3000.0, 2000.0, 0.0});
  EXPECT_NEAR(below.depth_m, 14.5, 1e-4);
  EXPECT_NEAR(below.ned_from_station_m.y(), 3.0, 1e-9);
  EXPECT_GT(below.longitude_deg, 121.6);
  // The station's own position is the survey's.
  const NavigationFix at = CameraNavigationFix(Survey(37.0), Eigen::Vector3d::Zero());
  EXPECT_NEAR(at.latitude_deg, 38.9, 1e-12);
  EXPECT_NEAR(at.longitude_deg, 121.6, 1e-12);
  EXPECT_NEAR(at.depth_m, 12.5, 1e-6);  // GeographicLib round trip: nm
}

}  // namespace
}  // namespace dockbench::navigation

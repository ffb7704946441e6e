#include "dockbench/pose/layout.h"

#include <gtest/gtest.h>

namespace dockbench {
namespace {

TEST(Layout, PaperStationIsEightLightsOn600mm) {
  const Layout l = MakePaperStationLayout();
  ASSERT_EQ(l.landmarks.size(), 8u);
  for (const auto& m : l.landmarks) {
    EXPECT_NEAR(m.position_in_station_mm.norm(), 600.0, 1e-9);
    EXPECT_EQ(m.position_in_station_mm.z(), 0.0);
  }
  EXPECT_NEAR(
      (l.landmarks[0].position_in_station_mm - l.landmarks[1].position_in_station_mm)
          .norm(),
      2 * 600 * std::sin(M_PI / 8), 1e-9);
  std::string why;
  EXPECT_TRUE(l.Validate(&why)) << why;
  EXPECT_TRUE(FitLayoutPlane(l.Positions()).planar);
}

TEST(Layout, RingStartAngle) {
  const Layout l = MakeRingLayout(4, 100.0, 45.0);
  EXPECT_NEAR(l.landmarks[0].position_in_station_mm.x(), 100 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(l.landmarks[0].position_in_station_mm.y(), 100 / std::sqrt(2.0), 1e-9);
}

}  // namespace
}  // namespace dockbench

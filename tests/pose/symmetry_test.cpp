// Layout symmetries (pose/symmetry.h): which relabelings leave a layout
// unchanged, within a tolerance, on rings and on the pool station's drawing.
#include "dockbench/pose/symmetry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.h"

namespace dockbench {
namespace {

using test_fixtures::FixtureLayout;

TEST(LayoutSymmetry, RingIsAmbiguousUntilALightIsDistinguished) {
  const SymmetryReport ring = FindLayoutSymmetries(FixtureLayout("paper_ring8"), 1.0);
  EXPECT_EQ(ring.symmetries.size(), 7u);  // rotations by k * 45 deg about the axis
  EXPECT_TRUE(ring.correspondence_ambiguous);
  const SymmetryReport marked =
      FindLayoutSymmetries(FixtureLayout("ring8_distinguished"), 1.0);
  EXPECT_EQ(marked.symmetries.size(), 7u);
  EXPECT_EQ(marked.surviving, 0);
  EXPECT_FALSE(marked.correspondence_ambiguous);
  EXPECT_NE(marked.explanation.find("broken by the lights' attributes"),
            std::string::npos);
  const SymmetryReport mast =
      FindLayoutSymmetries(FixtureLayout("ring8_plus_offplane"), 1.0);
  EXPECT_TRUE(mast.symmetries.empty());
  EXPECT_FALSE(mast.correspondence_ambiguous);
  EXPECT_EQ(FindLayoutSymmetries(FixtureLayout("ring4"), 1.0).surviving, 3);
  EXPECT_EQ(FindLayoutSymmetries(FixtureLayout("ring12"), 1.0).surviving, 11);
  EXPECT_EQ(FindLayoutSymmetries(FixtureLayout("two_depths"), 1.0).surviving, 3);
}

TEST(LayoutSymmetry, NearSymmetryWithinTolerance) {
  // The donn_light spacing (alternating 36 / 54 deg gaps) is 4-fold exactly,
  // and 8-fold only for a tolerance above the 9 deg offset of its lights.
  Layout l;
  l.name = "donn";
  const double angles[8] = {27, 63, 117, 153, 207, 243, 297, 333};
  for (int k = 0; k < 8; ++k) {
    Landmark m;
    m.id = k;
    m.position_in_station_mm = {600 * std::cos(angles[k] * M_PI / 180),
                                600 * std::sin(angles[k] * M_PI / 180), 0};
    l.landmarks.push_back(m);
  }
  EXPECT_EQ(FindLayoutSymmetries(l, 1.0).surviving, 3);
  // 9 deg on a 600 mm radius is 94 mm of chord.
  EXPECT_EQ(FindLayoutSymmetries(l, 100.0).surviving, 7);
}

// The pool station's drawing (fixtures/layouts/donn_pool_station_drawing.yaml):
// lights 1-8 on 1061 mm at the drawn angles, 4-fold symmetric (quarter and
// half turns about the axis), and the symmetries named by the layout's ids.

TEST(LayoutSymmetry, PoolStationDrawingIsFourFold) {
  const Layout drawing = FixtureLayout("donn_pool_station_drawing");
  ASSERT_EQ(drawing.landmarks.size(), 8u);
  const double drawn_deg[8] = {63, 27, 333, 297, 243, 207, 153, 117};
  for (int k = 0; k < 8; ++k) {
    const Landmark& m = drawing.landmarks[k];
    EXPECT_EQ(m.id, k + 1);
    EXPECT_NEAR(m.position_in_station_mm.head<2>().norm(), 1061.0, 1e-3);
    // Drawing: counter-clockwise from +x with y up; station: y down.
    const double a =
        std::atan2(-m.position_in_station_mm.y(), m.position_in_station_mm.x()) * 180.0 /
        M_PI;
    EXPECT_NEAR(std::remainder(a - drawn_deg[k], 360.0), 0.0, 1e-4)
        << m.id;  // positions to 1 um
  }
  const SymmetryReport s = FindLayoutSymmetries(drawing, 1.0);
  EXPECT_EQ(s.surviving, 3);
  EXPECT_TRUE(s.correspondence_ambiguous);
  ASSERT_EQ(s.light_ids.size(), 8u);
  EXPECT_EQ(s.light_ids.front(), 1);
  for (const auto& sym : s.symmetries)
    EXPECT_TRUE(std::abs(sym.angle_deg - 90.0) < 1e-3 ||
                std::abs(sym.angle_deg - 180.0) < 1e-3)
        << sym.angle_deg;
}

}  // namespace
}  // namespace dockbench

// Detectability (layout/detectability.h): a light's pixel size and
// brightness against hand-computed values, and the usable range.
#include "dockbench/layout/detectability.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dockbench/layout/check.h"  // CellCamFromStation
#include "test_layouts.h"

namespace dockbench::layout {
namespace {

using test_layouts::OneCell;

TEST(Detectability, HandComputedFrontalRing) {
  const CameraModel camera = MakePinholeCamera(1000.0, 1280, 960);
  const Layout ring = MakePaperStationLayout();
  Envelope e = OneCell(5.0, 1.0, 1);
  const Rigid3d pose = CellCamFromStation(5.0, 0.0, 0.0);
  EXPECT_TRUE(pose.translation.isApprox(Eigen::Vector3d(0, 0, 5000)));
  const Detectability d = EvaluateDetectability(camera, ring, pose, e, e.water[0]);
  // Neighbours 2 R sin(22.5 deg) = 459.2 mm apart at 5 m: 91.85 px.
  EXPECT_NEAR(d.min_separation_px, 1000.0 * 2 * 600 * std::sin(M_PI / 8) / 5000.0, 1e-6);
  // A 30 mm light at sqrt(5000^2 + 600^2) mm: 5.96 px.
  EXPECT_NEAR(d.blob_diameter_px, 1000.0 * 30.0 / std::hypot(5000.0, 600.0), 1e-9);
  EXPECT_EQ(d.in_image, 8);
  EXPECT_EQ(d.facing, 8);
  EXPECT_TRUE(d.all_usable());
  // At 1 m the lights at +-90 deg (600 px above and below the centre) leave
  // the 960-px-high image; the ones at 45 deg (424 px) stay.
  const Detectability near =
      EvaluateDetectability(camera, ring, CellCamFromStation(1.0, 0, 0), e, e.water[0]);
  EXPECT_EQ(near.in_image, 6);
  EXPECT_FALSE(near.all_usable());
  // 70 deg off the axis, beyond a 60 deg emission half-angle: no light faces the camera.
  const Detectability side = EvaluateDetectability(
      camera, ring, CellCamFromStation(5.0, 70.0, 0), e, e.water[0]);
  EXPECT_EQ(side.facing, 0);
  EXPECT_EQ(side.detected, 0);
}

TEST(Detectability, UsableRangeMeetsTheThreshold) {
  Envelope e = OneCell(5.0, 1.0, 1);
  e.detection_threshold = 1e-3;
  for (double c : {0.0, 0.05, 0.3, 0.8}) {
    const double d = MaxUsableRangeM(e, {"w", c});
    EXPECT_NEAR(ReceivedIrradiance(1.0, c, d), 1e-3, 1e-9) << c;
  }
  // Clear water without attenuation: 1 / d^2 = 1e-3 gives d = sqrt(1000).
  EXPECT_NEAR(MaxUsableRangeM(e, {"vacuum", 0.0}), std::sqrt(1000.0), 1e-6);
  EXPECT_LT(MaxUsableRangeM(e, {"turbid", 0.8}), MaxUsableRangeM(e, {"clear", 0.05}));
}

}  // namespace
}  // namespace dockbench::layout

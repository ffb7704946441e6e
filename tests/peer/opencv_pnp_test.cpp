#include "dockbench/peer/opencv_pnp.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace dockbench::peer {
namespace {

TEST(OpenCvPnp, EveryMethodRecoversExactRingPose) {
  const CameraModel camera = testing::TestCamera();
  const auto P = MakePaperStationLayout().Positions();
  const Rigid3d truth = MakeCamFromStation({15, -20, 70}, {250, -150, 4500});
  const auto pixels = *ProjectPoints(camera, P, truth);
  for (auto m : {OpenCvPnpMethod::kIterative, OpenCvPnpMethod::kEpnp,
                 OpenCvPnpMethod::kSqpnp, OpenCvPnpMethod::kIppe})
    for (bool lm : {false, true}) {
      const OpenCvPnpResult r = SolveOpenCvPnp(camera, P, pixels, m, lm);
      ASSERT_TRUE(r.ok()) << OpenCvPnpMethodName(m) << ": " << r.message;
      // OpenCV's EPnP alone is not exact on a planar ring (measured 0.4 % in
      // translation on this pose); everything else is.
      const double tol = (m == OpenCvPnpMethod::kEpnp && !lm) ? 1e-2 : 1e-4;
      EXPECT_TRUE(testing::PoseNear(truth, r.best().cam_from_station, tol, tol))
          << OpenCvPnpMethodName(m);
    }
}

TEST(OpenCvPnp, IppeOnNonPlanarPointsIsAStatusNotAnException) {
  auto rng = testing::TestRng();
  const CameraModel camera = testing::TestCamera();
  const auto P = testing::RandomPoints(&rng, 10, false);
  const Rigid3d truth = MakeCamFromStation({0, 0, 0}, {0, 0, 6000});
  const OpenCvPnpResult r = SolveOpenCvPnp(camera, P, *ProjectPoints(camera, P, truth),
                                           OpenCvPnpMethod::kIppe, false);
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.message.empty());
}

TEST(OpenCvPnp, NamesRoundTrip) {
  for (auto m : {OpenCvPnpMethod::kIterative, OpenCvPnpMethod::kEpnp,
                 OpenCvPnpMethod::kSqpnp, OpenCvPnpMethod::kIppe})
    EXPECT_EQ(ParseOpenCvPnpMethod(OpenCvPnpMethodName(m)), m);
  EXPECT_FALSE(ParseOpenCvPnpMethod("p3p"));
}

}  // namespace
}  // namespace dockbench::peer

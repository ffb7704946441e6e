#include "dockbench/pose/synthetic.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace dockbench {
namespace {

// The sampler draws yaw, pitch, roll, then the bearing's x and y, in that
// order, whichever compiler built it (a call's arguments are evaluated in an
// unspecified order: gcc and clang differed), so a seed gives one pose.
TEST(Synthetic, ASeedGivesOnePoseWhicheverCompilerBuiltIt) {
  const CameraModel camera = testing::TestCamera();
  DockingPoseSampler s;
  s.range_mm = 7000.0;
  s.field_fraction = 0.6;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 sampled(seed), drawn(seed);
    const Rigid3d pose = SampleDockingPose(camera, s, &sampled);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    double u[5];
    for (double& value : u) value = unit(drawn);
    const YawPitchRollDeg angles{s.max_yaw_pitch_deg * u[0], s.max_yaw_pitch_deg * u[1],
                                 s.max_roll_deg * u[2]};
    const Eigen::Vector3d ray(
        s.field_fraction * 0.5 * camera.width_px / camera.fx_px * u[3],
        s.field_fraction * 0.5 * camera.height_px / camera.fy_px * u[4], 1.0);
    const Rigid3d expected = MakeCamFromStation(angles, s.range_mm * ray.normalized());
    EXPECT_TRUE(testing::PoseNear(expected, pose, 1e-12, 1e-9)) << "seed " << seed;
  }
}

}  // namespace
}  // namespace dockbench

#include "dockbench/pose/euler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_random.h"

namespace dockbench {
namespace {

TEST(Euler, ZeroIsIdentity) {
  EXPECT_TRUE(RotationFromYawPitchRoll({0, 0, 0}).isApprox(Eigen::Matrix3d::Identity()));
}

// The definitions of docs/frames.md, one axis at a time.
TEST(Euler, EachAngleTurnsAboutItsCameraAxis) {
  const Eigen::Matrix3d yaw = RotationFromYawPitchRoll({90, 0, 0});
  // Yaw about camera y (down): station +z (forward) turns to camera +x (right)... by
  // right hand: Ry(90) maps z -> x.
  EXPECT_TRUE((yaw * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_TRUE((yaw * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  const Eigen::Matrix3d pitch = RotationFromYawPitchRoll({0, 90, 0});
  // Rx(90) maps y -> z and z -> -y.
  EXPECT_TRUE(
      (pitch * Eigen::Vector3d::UnitZ()).isApprox(-Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE(
      (pitch * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  const Eigen::Matrix3d roll = RotationFromYawPitchRoll({0, 0, 90});
  // Rz(90) maps x -> y.
  EXPECT_TRUE(
      (roll * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
}

TEST(Euler, OrderIsYawThenPitchThenRoll) {
  const YawPitchRollDeg a{20, -10, 35};
  const Eigen::Matrix3d expected = RotationFromYawPitchRoll({20, 0, 0}) *
                                   RotationFromYawPitchRoll({0, -10, 0}) *
                                   RotationFromYawPitchRoll({0, 0, 35});
  EXPECT_TRUE(RotationFromYawPitchRoll(a).isApprox(expected, 1e-14));
}

TEST(Euler, RoundTrips) {
  std::mt19937_64 rng = test_random::TestRng();
  std::uniform_real_distribution<double> ang(-179.9, 179.9), pitch(-89.9, 89.9);
  for (int k = 0; k < 10000; ++k) {
    const YawPitchRollDeg a{ang(rng), pitch(rng), ang(rng)};
    const YawPitchRollDeg b = YawPitchRollFromRotation(RotationFromYawPitchRoll(a));
    ASSERT_NEAR(a.yaw_deg, b.yaw_deg, 1e-8);
    ASSERT_NEAR(a.pitch_deg, b.pitch_deg, 1e-8);
    ASSERT_NEAR(a.roll_deg, b.roll_deg, 1e-8);
  }
}

TEST(Euler, GimbalLockKeepsTheRotation) {
  for (double p : {90.0, -90.0}) {
    const Eigen::Matrix3d R = RotationFromYawPitchRoll({30, p, 20});
    const YawPitchRollDeg b = YawPitchRollFromRotation(R);
    EXPECT_DOUBLE_EQ(b.roll_deg, 0.0);
    EXPECT_TRUE(RotationFromYawPitchRoll(b).isApprox(R, 1e-9));
  }
}

}  // namespace
}  // namespace dockbench

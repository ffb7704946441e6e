#include "dockbench/pose/estimate.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace dockbench {
namespace {

using testing::PoseNear;
using testing::TestCamera;
using testing::TestRng;

TEST(EstimatePose, ExactDataGivesTruthAndMirrorCandidate) {
  auto rng = TestRng();
  const CameraModel camera = TestCamera();
  const auto P = MakePaperStationLayout().Positions();
  int with_second = 0;
  for (int k = 0; k < 100; ++k) {
    DockingPoseSampler s;
    s.range_mm = 3000 + 120 * k;
    const Rigid3d truth = SampleDockingPose(camera, s, &rng);
    PoseEstimatorOptions options;
    options.pixel_sigma_px = 1.0;
    const PoseEstimate e = EstimatePose(camera, P, *ProjectPoints(camera, P, truth), options);
    ASSERT_TRUE(e.ok()) << e.message;
    EXPECT_TRUE(PoseNear(truth, e.best().cam_from_station, 1e-8, 1e-8)) << k;
    EXPECT_LT(e.best().rms_px, 1e-6);
    EXPECT_TRUE(e.covariance.valid) << e.covariance.message;
    // Where a second minimum exists it is distinct and costs more.
    if (e.candidates.size() > 1) {
      ++with_second;
      EXPECT_GT(e.candidates[1].cost, e.candidates[0].cost);
      EXPECT_GT(RotationDistanceRad(e.candidates[1].cam_from_station.rotation, truth.rotation),
                1e-3);
    }
  }
  // Beyond a few metres the planar ring nearly always has the mirror minimum.
  EXPECT_GT(with_second, 50);
}

TEST(EstimatePose, MirrorAboutLineOfSightIsAnInvolutionForFrontoParallelAxis) {
  const Rigid3d pose = MakeCamFromStation({25, -12, 40}, {300, -200, 6000});
  const Rigid3d m = MirrorAboutLineOfSight(pose, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  const Rigid3d mm = MirrorAboutLineOfSight(m, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(PoseNear(pose, mm, 1e-9, 1e-12));
  // Same station centre, normal reflected about the line of sight.
  EXPECT_TRUE(m.translation.isApprox(pose.translation));
  const Eigen::Vector3d v = pose.translation.normalized();
  EXPECT_NEAR((m.rotation * Eigen::Vector3d::UnitZ()).dot(v),
              (pose.rotation * Eigen::Vector3d::UnitZ()).dot(v), 1e-12);
}

TEST(EstimatePose, NoRefineStillScoresCandidates) {
  auto rng = TestRng();
  const CameraModel camera = TestCamera();
  const auto P = MakePaperStationLayout().Positions();
  const Rigid3d truth = SampleDockingPose(camera, {}, &rng);
  PoseEstimatorOptions options;
  options.refine = false;
  options.pixel_sigma_px = 1.0;
  const PoseEstimate e =
      EstimatePose(camera, P, AddPixelNoise(*ProjectPoints(camera, P, truth), 1.0, &rng), options);
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e.best().termination, "not refined");
  EXPECT_GT(e.best().rms_px, 0.0);
}

TEST(EstimatePose, BadInputGetsStatus) {
  const CameraModel camera = TestCamera();
  const auto P = MakePaperStationLayout().Positions();
  const Rigid3d truth = MakeCamFromStation({0, 0, 0}, {0, 0, 4000});
  auto pixels = *ProjectPoints(camera, P, truth);
  EXPECT_EQ(EstimatePose(camera, {P.begin(), P.begin() + 3}, {pixels.begin(), pixels.begin() + 3})
                .status,
            PoseStatus::kTooFewPoints);
  auto nan_pixels = pixels;
  nan_pixels[2].y() = std::nan("");
  EXPECT_EQ(EstimatePose(camera, P, nan_pixels).status, PoseStatus::kNonFiniteInput);
  PoseEstimatorOptions bad;
  bad.pixel_sigma_px = -1;
  EXPECT_EQ(EstimatePose(camera, P, pixels, bad).status, PoseStatus::kInvalidOptions);
  CameraModel broken = camera;
  broken.fx_px = 0;
  EXPECT_EQ(EstimatePose(broken, P, pixels).status, PoseStatus::kInvalidInput);
  // A failed estimate carries no candidate to misuse.
  EXPECT_TRUE(EstimatePose(camera, P, nan_pixels).candidates.empty());
}

}  // namespace
}  // namespace dockbench

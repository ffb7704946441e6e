#include "dockbench/pose/estimate.h"

#include <gtest/gtest.h>

#include "dockbench/peer/opencv_pnp.h"
#include "dockbench/pose/covariance.h"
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
    const PoseEstimate e =
        EstimatePose(camera, P, *ProjectPoints(camera, P, truth), options);
    ASSERT_TRUE(e.ok()) << e.message;
    EXPECT_TRUE(PoseNear(truth, e.best().cam_from_station, 1e-8, 1e-8)) << k;
    EXPECT_LT(e.best().rms_px, 1e-6);
    EXPECT_TRUE(e.covariance.valid) << e.covariance.message;
    // Where a second minimum exists it is distinct and costs more.
    if (e.candidates.size() > 1) {
      ++with_second;
      EXPECT_GT(e.candidates[1].cost, e.candidates[0].cost);
      EXPECT_GT(
          RotationDistanceRad(e.candidates[1].cam_from_station.rotation, truth.rotation),
          1e-3);
    }
  }
  // Beyond a few metres the planar ring nearly always has the mirror minimum.
  EXPECT_GT(with_second, 50);
}

// One sigma for every point and weights all 1: the weighted covariance is
// the homoscedastic one, with an attitude prior and a layout error too; a
// point with twice the sigma and half the weight counts a quarter as much
// in each, and a bad sigma or weight is a message, not a covariance.
TEST(WeightedPoseCovariance, ReducesToTheOneSigmaCovarianceAndRefusesBadWeights) {
  const CameraModel camera = testing::TestCamera();
  const auto P = MakePaperStationLayout().Positions();
  const Rigid3d pose = MakeCamFromStation({10, -15, 30}, {150, -100, 3000});
  RefineOptions options;
  options.attitude_prior = AttitudePrior{-15.0, 30.0, 5.0};
  options.prior_pixel_sigma_px = 0.4;
  const std::vector<double> sigmas(P.size(), 0.4), ones(P.size(), 1.0);
  const PoseCovariance uniform =
      ComputePoseCovariance(camera, P, {}, pose, 0.4, options, 20);
  const PoseCovariance weighted =
      ComputeWeightedPoseCovariance(camera, P, pose, sigmas, ones, options, 20);
  ASSERT_TRUE(uniform.valid && weighted.valid) << weighted.message;
  EXPECT_LT((weighted.covariance - uniform.covariance).norm(),
            1e-9 * uniform.covariance.norm());
  EXPECT_DOUBLE_EQ(weighted.pixel_sigma_px, 0.4);
  // Each point's weight the inverse of its sigma: sigma_k^2 H^-1, one light
  // known to half as well takes a quarter of its information.
  std::vector<double> s2 = sigmas, w2(P.size(), 1.0 / 0.4);
  s2[0] = 0.8;
  w2[0] = 1.0 / 0.8;
  options.attitude_prior.reset();
  Eigen::MatrixXd J;
  ASSERT_TRUE(ReprojectionJacobian(camera, P, pose, &J));
  Eigen::MatrixXd W = Eigen::MatrixXd::Identity(J.rows(), J.rows()) / (0.4 * 0.4);
  W(0, 0) = W(1, 1) = 1.0 / (0.8 * 0.8);
  const Matrix6d expected = (J.transpose() * W * J).inverse();
  const PoseCovariance one_worse = ComputeWeightedPoseCovariance(camera, P, pose, s2, w2);
  ASSERT_TRUE(one_worse.valid) << one_worse.message;
  EXPECT_LT((one_worse.covariance - expected).norm(), 1e-9 * expected.norm());
  for (const auto& [sig, w] :
       std::vector<std::pair<std::vector<double>, std::vector<double>>>{
           {std::vector<double>(P.size() - 1, 0.4), ones},
           {std::vector<double>(P.size(), std::nan("")), ones},
           {sigmas, std::vector<double>(P.size(), 0.0)}}) {
    const PoseCovariance bad = ComputeWeightedPoseCovariance(camera, P, pose, sig, w);
    EXPECT_FALSE(bad.valid);
    EXPECT_EQ(bad.message, "a positive, finite sigma (and weight) per point is needed");
  }
}

TEST(EstimatePose, MirrorAboutLineOfSightIsAnInvolutionForFrontoParallelAxis) {
  const Rigid3d pose = MakeCamFromStation({25, -12, 40}, {300, -200, 6000});
  const Rigid3d m =
      MirrorAboutLineOfSight(pose, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  const Rigid3d mm =
      MirrorAboutLineOfSight(m, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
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
  const PoseEstimate e = EstimatePose(
      camera, P, AddPixelNoise(*ProjectPoints(camera, P, truth), 1.0, &rng), options);
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e.best().termination, Termination::kNotRun);
  EXPECT_EQ(e.best().termination_message, "not refined");
  EXPECT_GT(e.best().rms_px, 0.0);
}

TEST(EstimatePose, BadInputGetsStatus) {
  const CameraModel camera = TestCamera();
  const auto P = MakePaperStationLayout().Positions();
  const Rigid3d truth = MakeCamFromStation({0, 0, 0}, {0, 0, 4000});
  auto pixels = *ProjectPoints(camera, P, truth);
  EXPECT_EQ(EstimatePose(camera, {P.begin(), P.begin() + 3},
                         {pixels.begin(), pixels.begin() + 3})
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

namespace dockbench {
namespace {

// The iteration cap must not decide the answer: on noisy ring frames out to
// 15 m (where the planar ambiguity's valley is long and flat) the best
// candidate is never worse than what a peer (IPPE + Levenberg-Marquardt
// over both of its solutions) reaches on the same pixels.
// Also with a cap of 10 iterations a pass: passes go on while one ends at
// its cap and still lowers the cost, and an unconverged candidate does not
// stand in for the mirror minimum.
class PeerComparison : public ::testing::TestWithParam<int> {};

TEST_P(PeerComparison, NeverWorseThanAPeerAtLongRange) {
  auto rng = testing::TestRng();
  PoseEstimatorOptions options;
  options.refine_options.max_iterations = GetParam();
  options.consistency_gate_sigmas = 0.0;  // the noise below goes past the default 2 px
  const CameraModel camera = testing::TestCamera();
  const auto P = MakePaperStationLayout().Positions();
  int worse = 0, compared = 0;
  std::string first_worse;
  for (int k = 0; k < 1000; ++k) {
    DockingPoseSampler s;
    s.range_mm = 8000 + 10 * k;
    const Rigid3d truth = SampleDockingPose(camera, s, &rng);
    const auto exact = ProjectPoints(camera, P, truth);
    if (!exact) continue;
    const auto pixels = AddPixelNoise(*exact, 0.5 + (k % 4), &rng);
    const PoseEstimate e = EstimatePose(camera, P, pixels, options);
    const peer::OpenCvPnpResult peer =
        peer::SolveOpenCvPnp(camera, P, pixels, peer::OpenCvPnpMethod::kIppe, true, true);
    if (!e.ok() || !peer.ok()) continue;
    ++compared;
    const double peer_cost = 0.5 * peer.best().rms_px * peer.best().rms_px * P.size();
    if (e.best().cost > peer_cost * (1.0 + 1e-6) + 1e-9) {
      ++worse;
      if (first_worse.empty())
        first_worse =
            "k " + std::to_string(k) + ": cost " + std::to_string(e.best().cost) + " (" +
            e.best().termination_message + ") vs the peer's " + std::to_string(peer_cost);
    }
  }
  EXPECT_GT(compared, 900);
  EXPECT_EQ(worse, 0) << first_worse;
}

INSTANTIATE_TEST_SUITE_P(IterationCaps, PeerComparison, ::testing::Values(50, 10));

}  // namespace
}  // namespace dockbench

namespace dockbench {
namespace {

// Garbage is not "ok": random pixels fit at hundreds of px RMS are an
// inconsistent fit; fits with noise at the stated sigma pass the gate at
// its stated rate (0.1 %), and the gate can be turned off.
TEST(EstimatePose, ChiSquareGateSeparatesGarbageFromNoise) {
  auto rng = testing::TestRng();
  const CameraModel camera = testing::TestCamera();
  const auto P = MakePaperStationLayout().Positions();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int garbage_ok = 0, garbage_inconsistent = 0, noisy_rejected = 0, noisy = 0;
  for (int k = 0; k < 200; ++k) {
    std::vector<Eigen::Vector2d> random;
    for (std::size_t i = 0; i < P.size(); ++i)
      random.push_back(Eigen::Vector2d{1280 * u(rng), 960 * u(rng)});
    const PoseEstimate e = EstimatePose(camera, P, random);
    garbage_ok += e.ok();
    if (e.status == PoseStatus::kInconsistentFit) {
      ++garbage_inconsistent;
      EXPECT_NE(e.message.find("chi-square"), std::string::npos) << e.message;
      EXPECT_FALSE(e.candidates.empty());  // the pose is still there to look at
    }
  }
  EXPECT_EQ(garbage_ok, 0);
  EXPECT_GT(garbage_inconsistent, 150);
  for (int k = 0; k < 2000; ++k) {
    DockingPoseSampler s;
    s.range_mm = 3000 + 5 * k;
    const auto exact = ProjectPoints(camera, P, SampleDockingPose(camera, s, &rng));
    if (!exact) continue;
    PoseEstimatorOptions options;
    options.pixel_sigma_px = 1.5;
    const PoseEstimate e =
        EstimatePose(camera, P, AddPixelNoise(*exact, 1.5, &rng), options);
    ++noisy;
    noisy_rejected += e.status == PoseStatus::kInconsistentFit;
  }
  EXPECT_GT(noisy, 1900);
  EXPECT_LE(noisy_rejected, noisy / 100)
      << "a 0.1 % gate rejected " << noisy_rejected << " of " << noisy;
  PoseEstimatorOptions off;
  off.consistency_gate_sigmas = 0.0;
  std::vector<Eigen::Vector2d> random;
  for (std::size_t i = 0; i < P.size(); ++i)
    random.push_back(Eigen::Vector2d{1280 * u(rng), 960 * u(rng)});
  const PoseEstimate e = EstimatePose(camera, P, random, off);
  EXPECT_NE(e.status, PoseStatus::kInconsistentFit);
}

}  // namespace
}  // namespace dockbench

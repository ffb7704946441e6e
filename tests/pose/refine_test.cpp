#include "dockbench/pose/refine.h"

#include <gtest/gtest.h>

#include "dockbench/pose/covariance.h"
#include "test_util.h"

namespace dockbench {
namespace {

using testing::PoseNear;
using testing::TestRng;

CameraModel DistortedCamera() {
  CameraModel c = MakePinholeCamera(900.0, 1280, 960);
  c.distortion_model = DistortionModel::kRadTan;
  c.distortion = {-0.28, 0.09, 0.0008, -0.0004, -0.012, 0, 0, 0};
  c.num_distortion = 5;
  return c;
}

Rigid3d Perturb(const Rigid3d& pose, double rot_rad, double rel_t, std::mt19937_64* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Rigid3d out = pose;
  out.rotation = RotationFromAngleAxis(
                     rot_rad * Eigen::Vector3d{n(*rng), n(*rng), n(*rng)}.normalized()) *
                 pose.rotation;
  out.translation += rel_t * pose.translation.norm() *
                     Eigen::Vector3d{n(*rng), n(*rng), n(*rng)}.normalized();
  return out;
}

TEST(Refine, ConvergesToTruthThroughDistortion) {
  auto rng = TestRng();
  const CameraModel camera = DistortedCamera();
  const auto P = MakePaperStationLayout().Positions();
  for (int k = 0; k < 100; ++k) {
    DockingPoseSampler s;
    s.range_mm = 2000 + 100 * k;
    s.field_fraction = 0.8;  // out where distortion matters
    const Rigid3d truth = SampleDockingPose(camera, s, &rng);
    const auto pixels = ProjectPoints(camera, P, truth);
    ASSERT_TRUE(pixels);
    const RefineResult r =
        RefinePose(camera, P, *pixels, Perturb(truth, 0.05, 0.05, &rng), {});
    ASSERT_TRUE(r.usable) << r.termination_message;
    EXPECT_TRUE(PoseNear(truth, r.cam_from_station, 1e-8, 1e-8)) << "trial " << k;
    EXPECT_LT(r.rms_px, 1e-6);
    EXPECT_EQ(r.residuals_px.size(), P.size());
  }
}

// Both solvers (TinySolver without a loss, Ceres with one) report how they
// ended in one vocabulary: a converged solve, one stopped at a cap of one
// iteration per pass from far off, and refused input.
TEST(Refine, TerminationSaysHowEachSolverEnded) {
  auto rng = TestRng();
  const CameraModel camera = testing::TestCamera();
  const auto P = MakePaperStationLayout().Positions();
  const Rigid3d truth = MakeCamFromStation({10, -5, 20}, {150, -80, 6000});
  const auto pixels = AddPixelNoise(*ProjectPoints(camera, P, truth), 0.3, &rng);
  const Rigid3d start = Perturb(truth, 0.15, 0.2, &rng);
  for (const RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber}) {
    RefineOptions options;
    options.loss = loss;
    const RefineResult converged = RefinePose(camera, P, pixels, start, options);
    ASSERT_TRUE(converged.usable) << converged.termination_message;
    EXPECT_EQ(converged.termination, Termination::kConverged)
        << converged.termination_message;
    EXPECT_EQ(converged.termination_message.rfind("converged: ", 0), 0u);
    options.max_iterations = 1;
    const RefineResult capped = RefinePose(camera, P, pixels, start, options);
    EXPECT_EQ(capped.termination, Termination::kIterationLimit)
        << TerminationName(capped.termination) << ": " << capped.termination_message;
  }
  const RefineResult refused = RefinePose(camera, P, {}, start, {});
  EXPECT_FALSE(refused.usable);
  EXPECT_EQ(refused.termination, Termination::kNotRun);
  EXPECT_EQ(refused.termination_message, "invalid input");
  EXPECT_STREQ(TerminationName(Termination::kIterationLimit), "iteration_limit");
}

TEST(Refine, RobustLossDownweightsAnOutlier) {
  auto rng = TestRng();
  const CameraModel camera = testing::TestCamera();
  const auto P = MakeRingLayout(12, 600).Positions();
  const Rigid3d truth = MakeCamFromStation({15, -10, 40}, {200, -100, 4000});
  auto pixels = AddPixelNoise(*ProjectPoints(camera, P, truth), 0.5, &rng);
  pixels[3] += Eigen::Vector2d(40, -30);  // one light far off
  RefineOptions plain, cauchy;
  cauchy.loss = RobustLoss::kCauchy;
  cauchy.loss_scale_px = 1.0;
  const RefineResult a = RefinePose(camera, P, pixels, truth, plain);
  const RefineResult b = RefinePose(camera, P, pixels, truth, cauchy);
  ASSERT_TRUE(a.usable && b.usable)
      << a.termination_message << " / " << b.termination_message;
  const double err_plain = (a.cam_from_station.translation - truth.translation).norm();
  const double err_robust = (b.cam_from_station.translation - truth.translation).norm();
  EXPECT_LT(err_robust, 0.3 * err_plain) << err_robust << " vs " << err_plain;
  EXPECT_GT(b.residuals_px[3].norm(),
            30.0);  // the outlier stays visible in the residuals
}

// A point known less well (a light cut by the image's edge, its centroid
// biased inwards) weighs less: with its weight at its sigma's ratio to the
// others' the pose is as good as without it, and as the weighted least-squares
// solution it is, the cost's gradient vanishes there (the plain solve's does
// not: its pose differs). Weights are per point, positive and finite.
TEST(Refine, AWeightedPointPullsThePoseByItsWeight) {
  auto rng = TestRng();
  const CameraModel camera = testing::TestCamera();
  const auto P = MakeRingLayout(8, 600).Positions();
  const Rigid3d truth = MakeCamFromStation({8, -5, 20}, {150, -100, 3000});
  auto pixels = AddPixelNoise(*ProjectPoints(camera, P, truth), 0.05, &rng);
  pixels[0] += Eigen::Vector2d(-4.0, 1.0);  // biased inwards, as a cut light's
  std::vector<double> weights(P.size(), 1.0);
  weights[0] = 0.05 / 2.0;  // sigma 2 px against 0.05 px
  const RefineResult plain = RefinePose(camera, P, pixels, truth, {});
  const RefineResult weighted = RefinePose(camera, P, pixels, truth, {}, weights);
  auto P7 = P;
  auto px7 = pixels;
  P7.erase(P7.begin());
  px7.erase(px7.begin());
  const RefineResult without = RefinePose(camera, P7, px7, truth, {});
  ASSERT_TRUE(plain.usable && weighted.usable && without.usable);
  const auto error = [&](const RefineResult& r) {
    return RotationDistanceRad(r.cam_from_station.rotation, truth.rotation);
  };
  EXPECT_GT(error(plain), 5.0 * error(without)) << error(plain) << " " << error(without);
  EXPECT_LT(error(weighted), 1.5 * error(without)) << error(weighted);
  // The weighted cost is what the weighted solve minimises: lower there than
  // at the plain solve's pose; the reported residuals stay unweighted.
  EXPECT_LT(weighted.cost,
            EvaluatePose(camera, P, pixels, plain.cam_from_station, {}, weights).cost);
  EXPECT_NEAR(weighted.residuals_px[0].norm(),
              (*Project(camera, weighted.cam_from_station * P[0]) - pixels[0]).norm(),
              1e-9);
  // Equal weights are the plain solve, whatever their size (to the solver's
  // tolerances, which are relative to the cost).
  const RefineResult halves =
      RefinePose(camera, P, pixels, truth, {}, std::vector<double>(P.size(), 0.5));
  EXPECT_LT(RotationDistanceRad(halves.cam_from_station.rotation,
                                plain.cam_from_station.rotation),
            1e-7);
  for (const std::vector<double>& bad :
       {std::vector<double>(P.size() - 1, 1.0), std::vector<double>(P.size(), 0.0),
        std::vector<double>(P.size(), std::nan(""))}) {
    EXPECT_FALSE(RefinePose(camera, P, pixels, truth, {}, bad).usable);
    EXPECT_FALSE(EvaluatePose(camera, P, pixels, truth, {}, bad).usable);
  }
  // The robust-loss solver weighs the same way.
  RefineOptions huber;
  huber.loss = RobustLoss::kHuber;
  huber.loss_scale_px = 100.0;  // quadratic here: the plain weighted solve
  const RefineResult weighted_huber =
      RefinePose(camera, P, pixels, truth, huber, weights);
  ASSERT_TRUE(weighted_huber.usable) << weighted_huber.termination_message;
  EXPECT_LT(RotationDistanceRad(weighted_huber.cam_from_station.rotation,
                                weighted.cam_from_station.rotation),
            1e-7);
}

TEST(Refine, HuberEqualsPlainForSmallResiduals) {
  auto rng = TestRng();
  const CameraModel camera = testing::TestCamera();
  const auto P = MakePaperStationLayout().Positions();
  const Rigid3d truth = MakeCamFromStation({5, 5, 5}, {0, 0, 3000});
  const auto pixels = AddPixelNoise(*ProjectPoints(camera, P, truth), 0.2, &rng);
  RefineOptions huber;
  huber.loss = RobustLoss::kHuber;
  huber.loss_scale_px = 50.0;
  const RefineResult a = RefinePose(camera, P, pixels, truth, {});
  const RefineResult b = RefinePose(camera, P, pixels, truth, huber);
  EXPECT_TRUE(PoseNear(a.cam_from_station, b.cam_from_station, 1e-7, 1e-7));
}

TEST(Refine, AttitudePriorPullsTowardPrior) {
  auto rng = TestRng();
  const CameraModel camera = testing::TestCamera();
  const auto P = MakePaperStationLayout().Positions();
  const Rigid3d truth = MakeCamFromStation({20, 10, 0}, {0, 0, 12000});
  const auto pixels = AddPixelNoise(*ProjectPoints(camera, P, truth), 1.0, &rng);
  RefineOptions with_prior;
  with_prior.attitude_prior = AttitudePrior{10.0, 0.0, 0.01};  // very tight
  const RefineResult r = RefinePose(camera, P, pixels, truth, with_prior);
  ASSERT_TRUE(r.usable);
  const YawPitchRollDeg ypr = YawPitchRollFromRotation(r.cam_from_station.rotation);
  EXPECT_NEAR(ypr.pitch_deg, 10.0, 0.05);
  EXPECT_NEAR(ypr.roll_deg, 0.0, 0.05);
}

// Screening (the light matcher's hypotheses): a wrong correspondence leaves
// large residuals and converges slowly; screened, it stops in fewer
// iterations with the cost within 1e-3 of the full solve's; a right one,
// screened and then refined fully, ends where the full solve does.
TEST(Refine, ScreeningStopsEarlyOnAWrongCorrespondenceAndPolishesToTheSameMinimum) {
  auto rng = TestRng();
  const CameraModel camera = DistortedCamera();
  const auto P = MakePaperStationLayout().Positions();
  RefineOptions screening;
  screening.screening_relative_cost = 1e-6;
  screening.max_iterations = 20;
  screening.max_passes = 2;
  int fewer = 0;
  for (int k = 0; k < 50; ++k) {
    DockingPoseSampler s;
    s.range_mm = 3000 + 200 * k;
    const Rigid3d truth = SampleDockingPose(camera, s, &rng);
    const auto right = AddPixelNoise(*ProjectPoints(camera, P, truth), 0.5, &rng);
    auto wrong = right;
    std::swap(wrong[1], wrong[4]);
    const Rigid3d start = Perturb(truth, 0.05, 0.05, &rng);
    const RefineResult full = RefinePose(camera, P, wrong, start, {});
    const RefineResult screened = RefinePose(camera, P, wrong, start, screening);
    ASSERT_TRUE(full.usable && screened.usable) << "trial " << k;
    EXPECT_LE(screened.iterations, full.iterations) << "trial " << k;
    fewer += screened.iterations < full.iterations;
    EXPECT_GE(screened.cost, full.cost * (1.0 - 1e-9)) << "trial " << k;
    EXPECT_LE(screened.cost, full.cost * (1.0 + 1e-3)) << "trial " << k;

    const RefineResult direct = RefinePose(camera, P, right, start, {});
    const RefineResult first = RefinePose(camera, P, right, start, screening);
    const RefineResult polished =
        RefinePose(camera, P, right, first.cam_from_station, {});
    ASSERT_TRUE(direct.usable && polished.usable) << "trial " << k;
    EXPECT_TRUE(PoseNear(direct.cam_from_station, polished.cam_from_station, 1e-7, 1e-7))
        << "trial " << k;
  }
  EXPECT_GT(fewer, 25);
}

TEST(Refine, RejectsBadOptionsAndInput) {
  const CameraModel camera = testing::TestCamera();
  const auto P = MakePaperStationLayout().Positions();
  const Rigid3d truth = MakeCamFromStation({0, 0, 0}, {0, 0, 3000});
  const auto pixels = *ProjectPoints(camera, P, truth);
  RefineOptions bad;
  bad.loss_scale_px = -1;
  EXPECT_FALSE(RefinePose(camera, P, pixels, truth, bad).usable);
  bad = {};
  bad.attitude_prior = AttitudePrior{0, 0, 0};
  EXPECT_FALSE(RefinePose(camera, P, pixels, truth, bad).usable);
  for (const double screening : {-1e-6, 1.0, std::nan("")}) {
    bad = {};
    bad.screening_relative_cost = screening;
    EXPECT_FALSE(RefinePose(camera, P, pixels, truth, bad).usable) << screening;
  }
  bad = {};
  bad.max_passes = 0;
  EXPECT_FALSE(RefinePose(camera, P, pixels, truth, bad).usable);
  Rigid3d nan_start = truth;
  nan_start.translation.x() = std::nan("");
  EXPECT_FALSE(RefinePose(camera, P, pixels, nan_start, {}).usable);
  EXPECT_FALSE(
      RefinePose(camera, P, {pixels.begin(), pixels.end() - 1}, truth, {}).usable);
}

// Jacobian against central finite differences of the projection.
TEST(Covariance, JacobianMatchesFiniteDifferences) {
  const CameraModel camera = DistortedCamera();
  const auto P = MakePaperStationLayout().Positions();
  const Rigid3d pose = MakeCamFromStation({12, -7, 33}, {300, 200, 3500});
  Eigen::MatrixXd J;
  ASSERT_TRUE(ReprojectionJacobian(camera, P, pose, &J));
  for (int p = 0; p < 6; ++p) {
    const double h = p < 3 ? 1e-6 : 1e-3;
    Rigid3d plus = pose, minus = pose;
    if (p < 3) {
      plus.rotation = RotationFromAngleAxis(h * Eigen::Vector3d::Unit(p)) * pose.rotation;
      minus.rotation =
          RotationFromAngleAxis(-h * Eigen::Vector3d::Unit(p)) * pose.rotation;
    } else {
      plus.translation[p - 3] += h;
      minus.translation[p - 3] -= h;
    }
    const auto a = *ProjectPoints(camera, P, plus), b = *ProjectPoints(camera, P, minus);
    for (std::size_t k = 0; k < P.size(); ++k) {
      const Eigen::Vector2d fd = (a[k] - b[k]) / (2 * h);
      EXPECT_NEAR(J(2 * k, p), fd.x(), 1e-5 * (1 + std::abs(fd.x())));
      EXPECT_NEAR(J(2 * k + 1, p), fd.y(), 1e-5 * (1 + std::abs(fd.y())));
    }
  }
}

TEST(Covariance, RankDeficiencyIsReported) {
  // Three points: 6 residuals, 6 unknowns, but the residual sigma cannot be
  // estimated; and 2 points cannot determine a pose at all.
  const CameraModel camera = testing::TestCamera();
  const auto P = MakePaperStationLayout().Positions();
  const Rigid3d pose = MakeCamFromStation({0, 0, 0}, {0, 0, 3000});
  const std::vector<Eigen::Vector3d> two(P.begin(), P.begin() + 2);
  const PoseCovariance c = CramerRaoBound(camera, two, pose, 1.0);
  EXPECT_FALSE(c.valid);
  EXPECT_FALSE(c.message.empty());
  const PoseCovariance ok = CramerRaoBound(camera, P, pose, 1.0);
  EXPECT_TRUE(ok.valid) << ok.message;
  EXPECT_GT(ok.position_rms_mm, 0.0);
}

}  // namespace
}  // namespace dockbench

// Monte-Carlo accuracy of the pose pipeline against the Cramer-Rao bound,
// covariance honesty, and the planar ambiguity at range. Seeded; CTest label
// "slow" (CI runs it).
#include <gtest/gtest.h>

#include <cmath>

#include "dockbench/peer/opencv_pnp.h"
#include "dockbench/pose/covariance.h"
#include "dockbench/pose/estimate.h"
#include "dockbench/pose/euler.h"
#include "test_util.h"

namespace dockbench {
namespace {

constexpr double kGrossRad = 10.0 * M_PI / 180.0;
constexpr int kTrials = 500;

struct MonteCarlo {
  double refined_rot_rms_rad = 0, refined_pos_rms_mm = 0;
  double rpnp_rot_rms_rad = 0, rpnp_pos_rms_mm = 0;
  double bound_rot_rms_rad = 0, bound_pos_rms_mm = 0;
};

// Random ring poses at one range: RMS errors of RPnP + refine and of RPnP
// alone, against the RMS Cramer-Rao bound over the same poses.
MonteCarlo RunRing(double range_mm, double sigma_px, std::mt19937_64* rng) {
  const CameraModel camera = testing::TestCamera();
  const auto P = MakePaperStationLayout().Positions();
  DockingPoseSampler sampler;
  sampler.range_mm = range_mm;
  MonteCarlo mc;
  PoseEstimatorOptions refined, rpnp_only;
  refined.pixel_sigma_px = rpnp_only.pixel_sigma_px = sigma_px;
  // Accuracy of every fit, not the consistency gate (which rejects 0.1 % of these by
  // design).
  refined.consistency_gate_sigmas = 0.0;
  rpnp_only.refine = false;
  rpnp_only.add_planar_flip_candidates = false;
  for (int k = 0; k < kTrials; ++k) {
    const Rigid3d truth = SampleDockingPose(camera, sampler, rng);
    const auto pixels = AddPixelNoise(*ProjectPoints(camera, P, truth), sigma_px, rng);
    const PoseEstimate a = EstimatePose(camera, P, pixels, refined);
    const PoseEstimate b = EstimatePose(camera, P, pixels, rpnp_only);
    EXPECT_TRUE(a.ok() && b.ok());
    if (!a.ok() || !b.ok()) continue;
    const PoseCovariance bound = CramerRaoBound(camera, P, truth, sigma_px);
    EXPECT_TRUE(bound.valid);
    auto sq = [](double v) { return v * v; };
    mc.refined_rot_rms_rad +=
        sq(RotationDistanceRad(a.best().cam_from_station.rotation, truth.rotation));
    mc.refined_pos_rms_mm +=
        (a.best().cam_from_station.translation - truth.translation).squaredNorm();
    mc.rpnp_rot_rms_rad +=
        sq(RotationDistanceRad(b.best().cam_from_station.rotation, truth.rotation));
    mc.rpnp_pos_rms_mm +=
        (b.best().cam_from_station.translation - truth.translation).squaredNorm();
    mc.bound_rot_rms_rad += sq(bound.rotation_rms_rad);
    mc.bound_pos_rms_mm += sq(bound.position_rms_mm);
  }
  for (double* v : {&mc.refined_rot_rms_rad, &mc.refined_pos_rms_mm, &mc.rpnp_rot_rms_rad,
                    &mc.rpnp_pos_rms_mm, &mc.bound_rot_rms_rad, &mc.bound_pos_rms_mm})
    *v = std::sqrt(*v / kTrials);
  return mc;
}

void ExpectNearBound(const MonteCarlo& mc, const char* label) {
  const double rot = mc.refined_rot_rms_rad / mc.bound_rot_rms_rad;
  const double pos = mc.refined_pos_rms_mm / mc.bound_pos_rms_mm;
  ::testing::Test::RecordProperty(std::string(label) + "_refined_rotation_over_bound",
                                  std::to_string(rot));
  ::testing::Test::RecordProperty(std::string(label) + "_refined_position_over_bound",
                                  std::to_string(pos));
  // Within 10 % of the bound; an estimate far below it would mean the bound is wrong.
  EXPECT_GT(rot, 0.9) << label;
  EXPECT_LT(rot, 1.1) << label;
  EXPECT_GT(pos, 0.9) << label;
  EXPECT_LT(pos, 1.1) << label;
  // RPnP alone within 3x.
  EXPECT_LT(mc.rpnp_rot_rms_rad / mc.bound_rot_rms_rad, 3.0) << label;
  EXPECT_LT(mc.rpnp_pos_rms_mm / mc.bound_pos_rms_mm, 3.0) << label;
}

TEST(PoseAccuracy, RefinedReachesCramerRaoBoundAt3mSigma1) {
  auto rng = testing::TestRng();
  ExpectNearBound(RunRing(3000, 1.0, &rng), "3m_sigma1");
}
TEST(PoseAccuracy, RefinedReachesCramerRaoBoundAt5mSigma1) {
  auto rng = testing::TestRng();
  ExpectNearBound(RunRing(5000, 1.0, &rng), "5m_sigma1");
}
TEST(PoseAccuracy, RefinedReachesCramerRaoBoundAt3mSigma3) {
  auto rng = testing::TestRng();
  ExpectNearBound(RunRing(3000, 3.0, &rng), "3m_sigma3");
}

// mrcal-style: the predicted 1-sigma of every reported quantity matches the
// Monte-Carlo spread of repeated noisy observations of one pose.
TEST(PoseAccuracy, PredictedSigmaMatchesMonteCarloSpread) {
  auto rng = testing::TestRng();
  const CameraModel camera = testing::TestCamera();
  const auto P = MakePaperStationLayout().Positions();
  const std::vector<Rigid3d> poses = {
      MakeCamFromStation({10, -15, 30}, {150, -100, 3000}),
      MakeCamFromStation({-25, 5, -60}, {-300, 200, 3000}),
      MakeCamFromStation({20, 20, 100}, {400, 300, 5000}),
      MakeCamFromStation({-30, -10, 170}, {-200, -350, 5000})};
  for (double sigma : {1.0, 3.0}) {
    for (std::size_t p = 0; p < poses.size(); ++p) {
      if (sigma > 1.0 && poses[p].translation.norm() > 4000)
        continue;  // 3 px only at 3 m
      const Rigid3d& truth = poses[p];
      PoseEstimatorOptions options;
      options.pixel_sigma_px = sigma;
      options.consistency_gate_sigmas =
          0.0;  // every trial's spread; the gate would drop 0.1 %
      Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero(), sum_sq = sum,
                                  predicted = sum;
      const YawPitchRollDeg ypr_true = YawPitchRollFromRotation(truth.rotation);
      for (int k = 0; k < kTrials; ++k) {
        const auto pixels = AddPixelNoise(*ProjectPoints(camera, P, truth), sigma, &rng);
        const PoseEstimate e = EstimatePose(camera, P, pixels, options);
        ASSERT_TRUE(e.ok() && e.covariance.valid);
        const YawPitchRollDeg ypr =
            YawPitchRollFromRotation(e.best().cam_from_station.rotation);
        Eigen::Matrix<double, 6, 1> v;
        v << ypr.yaw_deg - ypr_true.yaw_deg, ypr.pitch_deg - ypr_true.pitch_deg,
            ypr.roll_deg - ypr_true.roll_deg,
            e.best().cam_from_station.translation - truth.translation;
        sum += v;
        sum_sq += v.cwiseProduct(v);
        Eigen::Matrix<double, 6, 1> s;
        s << e.covariance.yaw_sigma_deg, e.covariance.pitch_sigma_deg,
            e.covariance.roll_sigma_deg, e.covariance.position_sigma_mm;
        predicted += s;
      }
      const Eigen::Matrix<double, 6, 1> mean = sum / kTrials;
      const Eigen::Matrix<double, 6, 1> spread =
          (sum_sq / kTrials - mean.cwiseProduct(mean)).cwiseSqrt();
      predicted /= kTrials;
      const char* names[6] = {"yaw", "pitch", "roll", "x", "y", "z"};
      for (int i = 0; i < 6; ++i)
        EXPECT_NEAR(predicted(i) / spread(i), 1.0, 0.2)
            << "pose " << p << " sigma " << sigma << " " << names[i] << ": predicted "
            << predicted(i) << " observed " << spread(i);
    }
  }
}

// A layout known to layout_sigma_mm (a drawing): the pixels come from the
// lights where they are, the estimate uses the drawing. The covariance with
// layout_sigma_mm states the spread (without it the noise alone is stated,
// 8-16x under here). At 5 m the ring's tilt is no longer linear in 20 mm
// offsets: its spread is 1.5-2x the stated (docs/pose.md).
TEST(PoseAccuracy, ALayoutErrorIsInThePredictedSigma) {
  auto rng = testing::TestRng();
  std::normal_distribution<double> mm(0.0, 1.0);
  const CameraModel camera = testing::TestCamera();
  const auto drawing = MakePaperStationLayout().Positions();
  const double sigma_px = 0.5, layout_mm = 20.0;
  const std::vector<Rigid3d> poses = {
      MakeCamFromStation({10, -15, 30}, {150, -100, 3000}),
      MakeCamFromStation({20, 20, 100}, {400, 300, 5000})};
  for (std::size_t p = 0; p < poses.size(); ++p) {
    const Rigid3d& truth = poses[p];
    PoseEstimatorOptions options;
    options.pixel_sigma_px = sigma_px;
    options.consistency_gate_sigmas = 0.0;
    Eigen::Matrix<double, 6, 1> sum_sq = Eigen::Matrix<double, 6, 1>::Zero(),
                                predicted = sum_sq, noise_only = sum_sq;
    for (int k = 0; k < kTrials; ++k) {
      std::vector<Eigen::Vector3d> built = drawing;
      for (Eigen::Vector3d& point : built)
        point += layout_mm * Eigen::Vector3d{mm(rng), mm(rng), mm(rng)};
      const auto pixels =
          AddPixelNoise(*ProjectPoints(camera, built, truth), sigma_px, &rng);
      const PoseEstimate e = EstimatePose(camera, drawing, pixels, options);
      ASSERT_TRUE(e.ok());
      const Rigid3d& pose = e.best().cam_from_station;
      Eigen::Matrix<double, 6, 1> v;
      v << AngleAxisFromRotation(pose.rotation * truth.rotation.transpose()),
          pose.translation - truth.translation;
      sum_sq += v.cwiseProduct(v);
      const PoseCovariance with =
          ComputePoseCovariance(camera, drawing, pixels, pose, sigma_px, {}, layout_mm);
      const PoseCovariance without =
          ComputePoseCovariance(camera, drawing, pixels, pose, sigma_px, {});
      ASSERT_TRUE(with.valid && without.valid);
      predicted += with.covariance.diagonal();
      noise_only += without.covariance.diagonal();
    }
    for (int i = 0; i < 6; ++i) {
      const double observed = std::sqrt(sum_sq(i) / kTrials);
      const double stated = std::sqrt(predicted(i) / kTrials);
      const double stated_noise = std::sqrt(noise_only(i) / kTrials);
      std::printf(
          "pose %zu component %d: observed %.4g, stated %.4g (noise alone %.4g)\n", p, i,
          observed, stated, stated_noise);
      if (p == 0 || i == 2 || i >= 3)
        EXPECT_NEAR(stated / observed, 1.0, 0.2) << "pose " << p << " component " << i;
      else
        EXPECT_GT(stated / observed, 0.45) << "pose " << p << " component " << i;
      EXPECT_LT(stated_noise / observed, 0.8) << "pose " << p << " component " << i;
    }
  }
}

// Lights that differ in worth: one of the station's eight known to 2 px (a
// core a rim cuts), the others to 0.2 px. The refinement weighs each by the
// median sigma over its own, as the image pipeline does, or all alike; the
// weighted covariance (each light's sigma and the weights the refinement
// used) states the error of either to 15 %, where one sigma for all, their
// RMS (0.73 px), states the weighted estimate at twice its error or more.
TEST(PoseAccuracy, LightsOfDifferentWorthAreEachInTheWeightedCovariance) {
  auto rng = testing::TestRng();
  std::normal_distribution<double> unit(0.0, 1.0);
  const CameraModel camera = testing::TestCamera();
  const auto P = MakePaperStationLayout().Positions();
  const Rigid3d truth = MakeCamFromStation({10, -15, 30}, {150, -100, 3000});
  std::vector<double> sigmas(P.size(), 0.2);
  sigmas[0] = 2.0;
  const auto exact = *ProjectPoints(camera, P, truth);
  for (const bool weighted : {true, false}) {
    std::vector<double> weights(P.size(), 1.0);
    for (std::size_t k = 0; k < P.size() && weighted; ++k) weights[k] = 0.2 / sigmas[k];
    RefineOptions options;
    options.prior_pixel_sigma_px = 0.2;
    Eigen::Matrix<double, 6, 1> sum_sq = Eigen::Matrix<double, 6, 1>::Zero(),
                                stated = sum_sq, one_sigma = sum_sq;
    for (int t = 0; t < kTrials; ++t) {
      std::vector<Eigen::Vector2d> pixels = exact;
      for (std::size_t k = 0; k < P.size(); ++k)
        pixels[k] += sigmas[k] * Eigen::Vector2d(unit(rng), unit(rng));
      const RefineResult r = RefinePose(camera, P, pixels, truth, options, weights);
      ASSERT_TRUE(r.usable);
      const Rigid3d& pose = r.cam_from_station;
      Eigen::Matrix<double, 6, 1> v;
      v << AngleAxisFromRotation(pose.rotation * truth.rotation.transpose()),
          pose.translation - truth.translation;
      sum_sq += v.cwiseProduct(v);
      const PoseCovariance c =
          ComputeWeightedPoseCovariance(camera, P, pose, sigmas, weights, options);
      const PoseCovariance rms = ComputePoseCovariance(camera, P, pixels, pose, 0.73);
      ASSERT_TRUE(c.valid && rms.valid) << c.message;
      stated += c.covariance.diagonal();
      one_sigma += rms.covariance.diagonal();
    }
    double worst_one_sigma = 0.0;
    for (int i = 0; i < 6; ++i) {
      const double observed = std::sqrt(sum_sq(i) / kTrials);
      const double s = std::sqrt(stated(i) / kTrials);
      const double o = std::sqrt(one_sigma(i) / kTrials);
      std::printf(
          "%s: component %d observed %.4g, weighted covariance %.4g, one sigma %.4g\n",
          weighted ? "weighted" : "unweighted", i, observed, s, o);
      EXPECT_NEAR(s / observed, 1.0, 0.15)
          << (weighted ? "weighted " : "unweighted ") << i;
      worst_one_sigma = std::max(worst_one_sigma, o / observed);
    }
    if (weighted) {
      EXPECT_GT(worst_one_sigma, 2.0);
    }
  }
}

struct FarRange {
  int best_gross = 0, covered_by_two_best = 0;
  int ippe_pair_covers = 0, ippe_raw_pair_covers = 0, ippe_lm_gross = 0;
  int prior_best_gross = 0;
};

FarRange RunFarRange(double range_mm, std::mt19937_64* rng) {
  const CameraModel camera = testing::TestCamera();
  const auto P = MakePaperStationLayout().Positions();
  DockingPoseSampler sampler;
  sampler.range_mm = range_mm;
  std::normal_distribution<double> prior_noise(0.0, 1.0);
  FarRange out;
  for (int k = 0; k < kTrials; ++k) {
    const Rigid3d truth = SampleDockingPose(camera, sampler, rng);
    const auto pixels = AddPixelNoise(*ProjectPoints(camera, P, truth), 1.0, rng);
    PoseEstimatorOptions options;
    options.pixel_sigma_px = 1.0;
    const PoseEstimate e = EstimatePose(camera, P, pixels, options);
    EXPECT_TRUE(e.ok());
    if (!e.ok()) continue;
    auto near = [&](const Rigid3d& pose) {
      return RotationDistanceRad(pose.rotation, truth.rotation) < kGrossRad;
    };
    out.best_gross += !near(e.best().cam_from_station);
    bool covered = false;
    for (std::size_t i = 0; i < std::min<std::size_t>(2, e.candidates.size()); ++i)
      covered = covered || near(e.candidates[i].cam_from_station);
    out.covered_by_two_best += covered;
    // IPPE + RefineLM as users run it (the best solution refined), and IPPE's
    // pair with both solutions refined: the like-for-like set to compare
    // with our refined candidates. Unrefined, IPPE's second solution is
    // sometimes near the truth where the cost has no minimum there at all
    // (docs/benchmarks.md); that is counted apart.
    const peer::OpenCvPnpResult ippe =
        peer::SolveOpenCvPnp(camera, P, pixels, peer::OpenCvPnpMethod::kIppe, true);
    const peer::OpenCvPnpResult ippe_pair =
        peer::SolveOpenCvPnp(camera, P, pixels, peer::OpenCvPnpMethod::kIppe, true, true);
    const peer::OpenCvPnpResult ippe_raw =
        peer::SolveOpenCvPnp(camera, P, pixels, peer::OpenCvPnpMethod::kIppe, false);
    EXPECT_TRUE(ippe.ok() && ippe_pair.ok() && ippe_raw.ok());
    if (ippe.ok() && ippe_pair.ok() && ippe_raw.ok()) {
      out.ippe_lm_gross += !near(ippe.best().cam_from_station);
      bool covered_refined = false, covered_raw = false;
      for (const auto& c : ippe_pair.candidates)
        covered_refined = covered_refined || near(c.cam_from_station);
      for (const auto& c : ippe_raw.candidates)
        covered_raw = covered_raw || near(c.cam_from_station);
      out.ippe_pair_covers += covered_refined;
      out.ippe_raw_pair_covers += covered_raw;
    }
    // A 1-degree attitude prior (pitch, roll) drawn around the truth.
    const YawPitchRollDeg ypr = YawPitchRollFromRotation(truth.rotation);
    PoseEstimatorOptions with_prior = options;
    with_prior.refine_options.attitude_prior = AttitudePrior{
        ypr.pitch_deg + prior_noise(*rng), ypr.roll_deg + prior_noise(*rng), 1.0};
    const PoseEstimate ep = EstimatePose(camera, P, pixels, with_prior);
    EXPECT_TRUE(ep.ok());
    if (ep.ok()) out.prior_best_gross += !near(ep.best().cam_from_station);
  }
  return out;
}

void ExpectFarRange(const FarRange& r, const char* label) {
  ::testing::Test::RecordProperty(std::string(label) + "_best_gross", r.best_gross);
  ::testing::Test::RecordProperty(std::string(label) + "_two_best_cover",
                                  r.covered_by_two_best);
  ::testing::Test::RecordProperty(std::string(label) + "_ippe_cover", r.ippe_pair_covers);
  ::testing::Test::RecordProperty(std::string(label) + "_ippe_raw_cover",
                                  r.ippe_raw_pair_covers);
  ::testing::Test::RecordProperty(std::string(label) + "_ippe_lm_gross", r.ippe_lm_gross);
  ::testing::Test::RecordProperty(std::string(label) + "_prior_best_gross",
                                  r.prior_best_gross);
  // At least as good as IPPE (+ RefineLM) on the same pixels. One trial in
  // 500 of slack keeps the test from hinging on a single rounding-level tie.
  EXPECT_GE(r.covered_by_two_best, r.ippe_pair_covers - 1) << label;
  EXPECT_LE(r.best_gross, r.ippe_lm_gross + 1) << label;
  // The prior must not make things worse, and helps where pitch/roll decide.
  EXPECT_LT(r.prior_best_gross, r.best_gross) << label;
  // The candidate set nearly always contains the truth.
  EXPECT_GT(r.covered_by_two_best, 0.95 * kTrials) << label;
}

TEST(PoseAccuracy, PlanarAmbiguityAt10m) {
  auto rng = testing::TestRng();
  ExpectFarRange(RunFarRange(10000, &rng), "10m");
}
TEST(PoseAccuracy, PlanarAmbiguityAt15m) {
  auto rng = testing::TestRng();
  ExpectFarRange(RunFarRange(15000, &rng), "15m");
}

}  // namespace
}  // namespace dockbench

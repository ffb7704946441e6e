#include "dockbench/pose/rpnp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "test_util.h"

namespace dockbench {
namespace {

using testing::Normalize;
using testing::PoseNear;
using testing::TestCamera;
using testing::TestRng;

// docs/rpnp.md step 3: for exact data every quartic vanishes at the true
// x = d_i2 / d_i1 - c1.
TEST(RpnpQuartic, VanishesAtTrueDepthRatio) {
  auto rng = TestRng();
  const CameraModel camera = TestCamera();
  for (int trial = 0; trial < 200; ++trial) {
    const auto P = testing::RandomPoints(&rng, 6, trial % 2 == 0);
    DockingPoseSampler sampler;
    sampler.range_mm = 3000.0 + 100.0 * trial;
    const Rigid3d pose = SampleDockingPose(camera, sampler, &rng);
    std::vector<Eigen::Vector3d> Xc, b;
    for (const auto& p : P) {
      Xc.push_back(pose * p);
      b.push_back(Xc.back().normalized());
    }
    const double c1 = b[0].dot(b[1]);
    const double s1 = std::sqrt(1 - c1 * c1);
    const double x_true = Xc[1].norm() / Xc[0].norm() - c1;
    const double D1 = (P[0] - P[1]).norm();
    for (int j = 2; j < 6; ++j) {
      const double c2 = b[0].dot(b[j]), c3 = b[1].dot(b[j]);
      const auto q =
          rpnp_internal::QuarticCoefficients(c1, c2, c3, s1, std::sqrt(1 - c2 * c2), D1,
                                             (P[0] - P[j]).norm(), (P[1] - P[j]).norm());
      const double h =
          (((q[0] * x_true + q[1]) * x_true + q[2]) * x_true + q[3]) * x_true + q[4];
      const double magnitude = std::abs(q[0]) + std::abs(q[1]) + std::abs(q[2]) +
                               std::abs(q[3]) + std::abs(q[4]);
      EXPECT_LT(std::abs(h), 1e-9 * magnitude) << "trial " << trial << " point " << j;
    }
  }
}

// The paper's ring from 3 m to 15 m, many orientations: exact recovery.
TEST(Rpnp, RecoversRingPoseExactly) {
  auto rng = TestRng();
  const CameraModel camera = TestCamera();
  const auto P = MakePaperStationLayout().Positions();
  int trials = 0;
  for (double range_m : {3.0, 5.0, 8.0, 10.0, 15.0}) {
    DockingPoseSampler sampler;
    sampler.range_mm = 1000.0 * range_m;
    for (int k = 0; k < 100; ++k) {
      const Rigid3d truth = SampleDockingPose(camera, sampler, &rng);
      const auto pixels = ProjectPoints(camera, P, truth);
      ASSERT_TRUE(pixels);
      const RpnpResult r = SolveRpnp(P, Normalize(*pixels, camera));
      ASSERT_TRUE(r.ok()) << r.message;
      EXPECT_TRUE(PoseNear(truth, r.candidates[0].cam_from_station, 1e-9, 1e-9))
          << "range " << range_m << " m, trial " << k;
      ++trials;
    }
  }
  EXPECT_EQ(trials, 500);
}

// Random planar and non-planar sets, n = 4 ... 100.
TEST(Rpnp, RecoversRandomPointSetsExactly) {
  auto rng = TestRng();
  const CameraModel camera = TestCamera();
  for (int n : {4, 5, 6, 8, 12, 20, 50, 100}) {
    for (bool planar : {true, false}) {
      for (int k = 0; k < 20; ++k) {
        const auto P = testing::RandomPoints(&rng, n, planar);
        DockingPoseSampler sampler;
        sampler.range_mm = 6000.0;
        sampler.max_roll_deg = 180.0;
        const Rigid3d truth = SampleDockingPose(camera, sampler, &rng);
        const auto pixels = ProjectPoints(camera, P, truth);
        ASSERT_TRUE(pixels);
        const RpnpResult r = SolveRpnp(P, Normalize(*pixels, camera));
        ASSERT_TRUE(r.ok()) << r.message;
        EXPECT_TRUE(PoseNear(truth, r.candidates[0].cam_from_station, 1e-9, 1e-9))
            << "n " << n << (planar ? " planar" : " non-planar") << " trial " << k;
      }
    }
  }
}

TEST(Rpnp, ResultDoesNotDependOnPointOrder) {
  auto rng = TestRng();
  const CameraModel camera = TestCamera();
  const auto P = MakePaperStationLayout().Positions();
  for (int k = 0; k < 50; ++k) {
    const Rigid3d truth = SampleDockingPose(camera, {}, &rng);
    const auto pixels = AddPixelNoise(*ProjectPoints(camera, P, truth), 1.0, &rng);
    const auto m = Normalize(pixels, camera);
    std::vector<int> order(P.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<Eigen::Vector3d> P2;
    std::vector<Eigen::Vector2d> m2;
    for (int i : order) {
      P2.push_back(P[i]);
      m2.push_back(m[i]);
    }
    const RpnpResult a = SolveRpnp(P, m), b = SolveRpnp(P2, m2);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_TRUE(PoseNear(a.candidates[0].cam_from_station,
                         b.candidates[0].cam_from_station, 1e-9, 1e-9));
    // The same physical axis pair was chosen.
    EXPECT_EQ(order[b.axis_i1], a.axis_i1);
    EXPECT_EQ(order[b.axis_i2], a.axis_i2);
  }
}

TEST(Rpnp, ForcedAxisPairChangesNothingOnExactData) {
  auto rng = TestRng();
  const CameraModel camera = TestCamera();
  const auto P = MakePaperStationLayout().Positions();
  const Rigid3d truth = SampleDockingPose(camera, {}, &rng);
  const auto m = Normalize(*ProjectPoints(camera, P, truth), camera);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) {
      if (i == j) continue;
      RpnpOptions options;
      options.forced_axis_pair = std::make_pair(i, j);
      const RpnpResult r = SolveRpnp(P, m, options);
      ASSERT_TRUE(r.ok()) << r.message;
      EXPECT_EQ(r.axis_i1, i);
      EXPECT_EQ(r.axis_i2, j);
      // Neighbouring lights make a short, badly conditioned axis: 1e-7 there.
      EXPECT_TRUE(PoseNear(truth, r.candidates[0].cam_from_station, 1e-7, 1e-7))
          << "pair " << i << "," << j;
    }
}

TEST(Rpnp, LinearSearchAboveThresholdStillExact) {
  auto rng = TestRng();
  const CameraModel camera = TestCamera();
  const auto P = testing::RandomPoints(&rng, 60, false);
  const Rigid3d truth = SampleDockingPose(camera, {}, &rng);
  const auto m = Normalize(*ProjectPoints(camera, P, truth), camera);
  RpnpOptions options;
  options.exhaustive_pair_search_max_n = 10;
  const RpnpResult r = SolveRpnp(P, m, options);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(PoseNear(truth, r.candidates[0].cam_from_station, 1e-9, 1e-9));
}

// ---- Degenerate and bad input: a status, never a NaN pose.

class RpnpBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    P = MakePaperStationLayout().Positions();
    truth = MakeCamFromStation({10, -5, 30}, {100, -50, 5000});
    m = Normalize(*ProjectPoints(camera, P, truth), camera);
  }
  CameraModel camera = TestCamera();
  std::vector<Eigen::Vector3d> P;
  std::vector<Eigen::Vector2d> m;
  Rigid3d truth;
};

TEST_F(RpnpBadInput, TooFewPoints) {
  for (int n : {0, 1, 2, 3}) {
    const RpnpResult r =
        SolveRpnp({P.begin(), P.begin() + n}, {m.begin(), m.begin() + n});
    EXPECT_EQ(r.status, PoseStatus::kTooFewPoints) << n;
    EXPECT_TRUE(r.candidates.empty());
    EXPECT_FALSE(r.message.empty());
  }
}

TEST_F(RpnpBadInput, MismatchedCounts) {
  m.pop_back();
  EXPECT_EQ(SolveRpnp(P, m).status, PoseStatus::kInvalidInput);
}

TEST_F(RpnpBadInput, NonFinite) {
  for (double bad : {std::nan(""), double(INFINITY), -double(INFINITY)}) {
    auto m2 = m;
    m2[3].x() = bad;
    EXPECT_EQ(SolveRpnp(P, m2).status, PoseStatus::kNonFiniteInput);
    auto P2 = P;
    P2[5].z() = bad;
    EXPECT_EQ(SolveRpnp(P2, m).status, PoseStatus::kNonFiniteInput);
  }
}

TEST_F(RpnpBadInput, DuplicatePoints) {
  P[4] = P[1];
  const RpnpResult r = SolveRpnp(P, m);
  EXPECT_EQ(r.status, PoseStatus::kDegenerate);
  EXPECT_NE(r.message.find("coincide"), std::string::npos) << r.message;
}

TEST_F(RpnpBadInput, AllPointsCoincide) {
  for (auto& p : P) p = Eigen::Vector3d(5, 5, 5);
  EXPECT_EQ(SolveRpnp(P, m).status, PoseStatus::kDegenerate);
}

TEST_F(RpnpBadInput, CollinearPoints) {
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 8; ++i)
    line.emplace_back(100.0 * i - 350.0, 0.5 * (100.0 * i - 350.0), 0);
  const auto ml = Normalize(*ProjectPoints(camera, line, truth), camera);
  const RpnpResult r = SolveRpnp(line, ml);
  EXPECT_EQ(r.status, PoseStatus::kDegenerate);
  EXPECT_NE(r.message.find("collinear"), std::string::npos) << r.message;
}

TEST_F(RpnpBadInput, AllPointsProjectToOnePixel) {
  const Rigid3d far = MakeCamFromStation({10, -5, 30}, {0, 0, 1e9});
  const auto mf = Normalize(*ProjectPoints(camera, P, far), camera);
  EXPECT_EQ(SolveRpnp(P, mf).status, PoseStatus::kDegenerate);
}

TEST_F(RpnpBadInput, PointsBehindTheCamera) {
  // Half the ring behind the camera: pixels of X/Z with Z < 0 are mirrored
  // rays. The solver must either refuse or return a pose with every point in
  // front of the camera; never a NaN.
  const Rigid3d straddling = MakeCamFromStation({80, 0, 0}, {0, 0, 100});
  std::vector<Eigen::Vector2d> mb;
  for (const auto& p : P) {
    const Eigen::Vector3d x = straddling * p;
    mb.emplace_back(x.x() / x.z(), x.y() / x.z());
  }
  const RpnpResult r = SolveRpnp(P, mb);
  if (r.ok()) {
    for (const auto& c : r.candidates) {
      ASSERT_TRUE(c.cam_from_station.AllFinite());
      for (const auto& p : P) EXPECT_GT((c.cam_from_station * p).z(), 0.0);
    }
  } else {
    EXPECT_EQ(r.status, PoseStatus::kNoSolution);
  }
}

TEST_F(RpnpBadInput, InvalidForcedPair) {
  RpnpOptions options;
  options.forced_axis_pair = std::make_pair(2, 2);
  EXPECT_EQ(SolveRpnp(P, m, options).status, PoseStatus::kInvalidOptions);
  options.forced_axis_pair = std::make_pair(0, 8);
  EXPECT_EQ(SolveRpnp(P, m, options).status, PoseStatus::kInvalidOptions);
}

TEST_F(RpnpBadInput, RandomGarbageNeverGivesNaN) {
  auto rng = TestRng();
  std::uniform_real_distribution<double> u(-1e3, 1e3), un(-2, 2);
  for (int k = 0; k < 2000; ++k) {
    const int n = 4 + k % 10;
    std::vector<Eigen::Vector3d> Pg;
    std::vector<Eigen::Vector2d> mg;
    for (int i = 0; i < n; ++i) {
      Pg.push_back(Eigen::Vector3d{u(rng), u(rng), k % 3 == 0 ? 0.0 : u(rng)});
      mg.push_back(Eigen::Vector2d{un(rng), un(rng)});
    }
    const RpnpResult r = SolveRpnp(Pg, mg);
    if (r.ok())
      for (const auto& c : r.candidates) {
        ASSERT_TRUE(c.cam_from_station.AllFinite());
        ASSERT_TRUE(std::isfinite(c.mean_reprojection_error));
      }
  }
}

}  // namespace
}  // namespace dockbench

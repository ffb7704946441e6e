// Layout design searches with a known answer: the winner beats the bundled
// rings on their own objective and breaks their symmetry (its bound
// recomputed here independently, its Monte Carlo against an independent
// run), the symmetry's cost on a rim, coverage of the final approach.
// Release only (LABEL slow): a minute under the sanitizers.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "design_problems.h"
#include "dockbench/layout/check.h"
#include "dockbench/layout/design.h"
#include "dockbench/pose/rigid3.h"

namespace dockbench::layout {
namespace {

using design_problems::kRaised;
using design_problems::Problem;
using test_layouts::Load;

void IndependentBound(const std::vector<Eigen::Vector3d>& P, const Rigid3d& pose,
                      double* rot_deg, double* pos_mm) {
  auto project = [&](const Eigen::Matrix<double, 6, 1>& x, const Eigen::Vector3d& p) {
    const Eigen::Vector3d w = x.head<3>();
    const double angle = w.norm();
    const Eigen::Matrix3d R_delta =
        angle > 0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix()
                  : Eigen::Matrix3d::Identity();
    const Eigen::Vector3d X =
        R_delta * (pose.rotation * p) + pose.translation + x.tail<3>();
    return Eigen::Vector2d(1000.0 * X.x() / X.z() + 640.0,
                           1000.0 * X.y() / X.z() + 480.0);
  };
  Eigen::MatrixXd J(2 * P.size(), 6);
  for (int k = 0; k < 6; ++k) {
    Eigen::Matrix<double, 6, 1> h = Eigen::Matrix<double, 6, 1>::Zero();
    h[k] = k < 3 ? 1e-6 : 1e-3;
    for (std::size_t i = 0; i < P.size(); ++i)
      J.block<2, 1>(2 * i, k) = (project(h, P[i]) - project(-h, P[i])) / (2 * h[k]);
  }
  const Eigen::Matrix<double, 6, 6> cov = (J.transpose() * J).inverse();
  *rot_deg = std::sqrt(cov.topLeftCorner<3, 3>().trace()) * 180.0 / M_PI;
  *pos_mm = std::sqrt(cov.bottomRightCorner<3, 3>().trace());
}

TEST(LayoutDesign, BeatsTheBundledRingsAndBreaksTheirSymmetry) {
  std::string error;
  const auto problem = Problem(kRaised, &error);
  ASSERT_TRUE(problem) << error;
  const DesignResult result = RunLayoutDesign(*problem);
  ASSERT_NE(result.best(), nullptr);
  const DesignCandidate& best = *result.best();
  ASSERT_TRUE(best.score.feasible) << best.score.violations.front();
  EXPECT_EQ(best.num_lights, 8);
  EXPECT_GE(best.score.symmetry_margin_sigma, 3.0);
  for (const char* name : {"paper_ring8.yaml", "ring8_distinguished.yaml"}) {
    const DesignScore bundled = ScoreLayout(*problem, Load(name));
    EXPECT_LE(best.score.objective, bundled.objective) << name;
    EXPECT_LT(bundled.symmetry_margin_sigma, 1e-6) << name;
    EXPECT_FALSE(bundled.feasible) << name;
  }
  // Every light where the spec allows it.
  for (const auto& l : best.layout.landmarks) {
    const double r = l.position_in_station_mm.head<2>().norm();
    EXPECT_GE(r, 300.0 - 0.1);
    EXPECT_LE(r, 600.0 + 0.1);
    EXPECT_LE(l.position_in_station_mm.z(), 0.0);
    EXPECT_GE(l.position_in_station_mm.z(), -250.0);
    for (const auto& o : best.layout.landmarks)
      if (o.id != l.id) {
        EXPECT_GE((o.position_in_station_mm - l.position_in_station_mm).norm(),
                  150.0 - 0.1);
      }
  }

  // The objective: the 95th percentile of the cells' rotation bound, here
  // from this file's own Jacobian (nine cells: the largest).
  std::vector<double> rot;
  for (double d : problem->envelope.distances_m)
    for (double b : problem->envelope.bearings_deg) {
      double r = 0, p = 0;
      IndependentBound(best.layout.Positions(), CellCamFromStation(d, b, 0.0), &r, &p);
      rot.push_back(r);
    }
  EXPECT_NEAR(best.score.objective, *std::max_element(rot.begin(), rot.end()),
              1e-4 * best.score.objective);

  // The finalist's Monte Carlo against an independent run (another seed,
  // more trials). Near range, no gross error: a cell's RMS from n trials is
  // good to about 1/sqrt(2n); three such sigmas of both runs.
  ASSERT_GT(best.score.monte_carlo_trials, 0);
  Envelope other = problem->envelope;
  other.seed = 99;
  other.trials_per_cell = 400;
  const LayoutCheckResult check = RunLayoutCheck(best.layout, problem->cameras[0], other);
  double mc = 0;
  for (const auto& c : check.cells) mc = std::max(mc, c.rotation_rms_deg);
  const double rel = 3.0 * std::sqrt(1.0 / (2 * best.score.monte_carlo_trials) +
                                     1.0 / (2 * other.trials_per_cell));
  EXPECT_NEAR(best.score.mc_rotation_p95_deg, mc, rel * mc);
  // And the bound holds where the linearisation does: Monte Carlo within 25 %.
  EXPECT_NEAR(mc, best.score.objective, 0.25 * best.score.objective);
}

TEST(LayoutDesign, OnARimTheSymmetryCostsAlmostNothing) {
  std::string error;
  const auto problem = Problem(R"(lights: 8
placement: {radius_mm: 600}
min_spacing_mm: 150
search: {seed: 2, starts: 3, iterations: 10, finalists: 1, finalist_trials: 20}
)",
                               &error);
  ASSERT_TRUE(problem) << error;
  const DesignResult result = RunLayoutDesign(*problem);
  ASSERT_TRUE(result.best() && result.best()->score.feasible);
  const DesignScore ring = ScoreLayout(*problem, Load("paper_ring8.yaml"));
  EXPECT_GE(result.best()->score.symmetry_margin_sigma, 3.0);
  EXPECT_LT(result.best()->score.objective, 1.01 * ring.objective);
}

TEST(LayoutDesign, PullsLightsIntoTheFinalApproachsImagesWhenCoverageIsRequired) {
  // At 0.7 m the camera sees 0.9 x 0.67 m: a 600 mm ring, not one light.
  const std::string envelope =
      "distances_m: [0.7, 4, 8]\nbearings_deg: [0]\ntrials_per_cell: 10\n";
  std::string error;
  const auto problem = Problem(R"(lights: 8
placement: {radius_mm: {min: 250, max: 600}}
min_spacing_mm: 120
constraints: {final_approach_coverage: 1.0}
search: {seed: 3, starts: 3, iterations: 15, finalists: 1, finalist_trials: 10}
)",
                               &error, envelope);
  ASSERT_TRUE(problem) << error;
  const DesignScore ring = ScoreLayout(*problem, Load("paper_ring8.yaml"));
  ASSERT_EQ(ring.final_cells, 1);
  EXPECT_EQ(ring.final_covered, 0);
  const DesignResult result = RunLayoutDesign(*problem);
  ASSERT_TRUE(result.best());
  EXPECT_TRUE(result.best()->score.feasible) << result.best()->score.violations.front();
  EXPECT_EQ(result.best()->score.final_covered, 1);
}

}  // namespace
}  // namespace dockbench::layout

// Layout design: the spec's bad input, the relabeling margin, the search's
// known answer (it must beat the bundled layouts on their own objective and
// break their symmetry), the bound recomputed here independently, the
// finalists' Monte Carlo against an independent run, and determinism.
#include "dockbench/layout/design.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "dockbench/io/file_util.h"
#include "dockbench/layout/check.h"
#include "dockbench/layout/design_json.h"
#include "dockbench/layout/design_spec.h"
#include "dockbench/pose/rigid3.h"
#include "dockbench/pose/symmetry.h"
#include "test_layouts.h"

namespace dockbench::layout {
namespace {

using test_layouts::kFixtures;
using test_layouts::Load;

std::string Text(const std::string& path) {
  std::string error;
  const auto t = io::ReadTextFile(path, &error);
  EXPECT_TRUE(t) << error;
  return t.value_or("");
}

// 3 to 9 m, three bearings: nine cells where a 600 mm ring fits the image
// of the 1280 x 960, f = 1000 px camera.
const char* kEnvelope = R"(distances_m: {min: 3, max: 9, count: 3}
bearings_deg: [-20, 0, 20]
pixel_sigma_px: 1.0
pointing_jitter_deg: 1.0
trials_per_cell: 40
seed: 3
)";

std::string Spec(const std::string& body) {
  return "camera: cam.yaml\nenvelope: env.yaml\n" + body;
}

std::optional<DesignProblem> Problem(const std::string& body, std::string* error,
                                     const std::string& envelope = kEnvelope) {
  return ParseDesignProblem(Spec(body), "spec.yaml",
                            {Text(kFixtures + "/cameras/pinhole_1280x960_f1000.yaml")},
                            envelope, "", error);
}

const char* kRaised = R"(lights: 8
placement: {radius_mm: {min: 300, max: 600}, max_height_mm: 250}
min_spacing_mm: 150
search: {seed: 5, starts: 4, iterations: 12, finalists: 2, finalist_trials: 60}
)";

TEST(DesignSpec, ContradictionsAreOneLineBeforeAnyWork) {
  std::string error;
  EXPECT_FALSE(
      Problem("lights: 12\nplacement: {radius_mm: 300}\nmin_spacing_mm: 400\n", &error));
  EXPECT_NE(error.find("spec.yaml: lights: 12 lights do not fit"), std::string::npos)
      << error;
  EXPECT_FALSE(
      Problem("lights: 8\nplacement: {radius_mm: 600, keep_out: [{centre_mm: "
              "[0, 0], radius_mm: 700}]}\n",
              &error));
  EXPECT_NE(error.find("placement.keep_out: every position"), std::string::npos) << error;
  EXPECT_FALSE(
      Problem("lights: {min: 9, max: 8}\nplacement: {radius_mm: 600}\n", &error));
  EXPECT_NE(error.find("lights: max is below min"), std::string::npos) << error;
  EXPECT_FALSE(Problem("lights: 8\nplacement: {radius_mm: .nan}\n", &error));
  EXPECT_NE(error.find("placement.radius_mm"), std::string::npos) << error;
  EXPECT_FALSE(
      Problem("lights: 8\nplacement: {radius_mm: 600}\nsearch: {starts: "
              "20000}\n",
              &error));
  EXPECT_NE(error.find("search.starts"), std::string::npos) << error;
  EXPECT_FALSE(
      Problem("lights: 8\nplacement: {radius_mm: 600}\nobjective: fastest\n", &error));
  EXPECT_NE(error.find("objective: 'fastest'"), std::string::npos) << error;
  EXPECT_FALSE(
      Problem("lights: 8\nplacement: {radius_mm: 600}\ncolours: [blue]\n"
              "colour_is_cue: true\n",
              &error));
  EXPECT_NE(error.find("colour_is_cue: needs at least two colours"), std::string::npos);
  EXPECT_FALSE(Problem("lights: 8\nplacement: {radius_mm: 600}\nbudget: 3\n", &error));
  EXPECT_NE(error.find("budget: unknown field"), std::string::npos) << error;
  EXPECT_TRUE(Problem(kRaised, &error)) << error;
}

TEST(NearestRelabeling, IsZeroForARingAndAgreesWithTheSymmetryFinder) {
  const Layout ring = MakeRingLayout(8, 600.0);
  EXPECT_LT(NearestRelabeling(ring, false).margin_mm, 1e-9);
  // One light moved 20 mm along the ring: the nearest relabeling (45 deg on)
  // is off by about that much, and the symmetry finder sees a symmetry just
  // above this margin and none just below it.
  Layout moved = ring;
  moved.landmarks[2].position_in_station_mm =
      Eigen::Vector3d(600.0 * std::cos(M_PI / 2 + 20.0 / 600.0),
                      600.0 * std::sin(M_PI / 2 + 20.0 / 600.0), 0.0);
  const RelabelingMargin m = NearestRelabeling(moved, false);
  EXPECT_GT(m.margin_mm, 5.0);
  EXPECT_LT(m.margin_mm, 20.0);
  EXPECT_FALSE(FindLayoutSymmetries(moved, 1.02 * m.margin_mm).symmetries.empty());
  EXPECT_TRUE(FindLayoutSymmetries(moved, 0.98 * m.margin_mm).symmetries.empty());
  // A colour that breaks every relabeling: none left when colours count.
  Layout coloured = ring;
  coloured.landmarks[0].colour = "white";
  EXPECT_TRUE(std::isinf(NearestRelabeling(coloured, true).margin_mm));
  EXPECT_LT(NearestRelabeling(coloured, false).margin_mm, 1e-9);
}

// The rotation and position bound (RMS, deg and mm) of one cell, from a
// central-difference Jacobian of the pinhole projection written here.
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

TEST(LayoutDesign, SeveralCamerasAreJudgedByTheWorst) {
  const std::string body = R"(lights: 8
placement: {radius_mm: 600}
search: {starts: 1, iterations: 0, finalists: 1, finalist_trials: 10}
)";
  const std::string pinhole = Text(kFixtures + "/cameras/pinhole_1280x960_f1000.yaml"),
                    pool = Text(kFixtures + "/cameras/donn_pool_720x576.yaml");
  std::string error;
  auto both = ParseDesignProblem("cameras: [a.yaml, b.yaml]\nenvelope: env.yaml\n" + body,
                                 "spec.yaml", {pinhole, pool}, kEnvelope, "", &error);
  ASSERT_TRUE(both) << error;
  auto a = ParseDesignProblem("camera: a.yaml\nenvelope: env.yaml\n" + body, "spec.yaml",
                              {pinhole}, kEnvelope, "", &error);
  auto b = ParseDesignProblem("camera: b.yaml\nenvelope: env.yaml\n" + body, "spec.yaml",
                              {pool}, kEnvelope, "", &error);
  ASSERT_TRUE(a && b) << error;
  const Layout ring = Load("paper_ring8.yaml");
  const DesignScore sa = ScoreLayout(*a, ring), sb = ScoreLayout(*b, ring),
                    s = ScoreLayout(*both, ring);
  EXPECT_EQ(s.objective, std::max(sa.objective, sb.objective));
  EXPECT_EQ(s.final_cells, sa.final_cells + sb.final_cells);
  EXPECT_EQ(s.cruise_cells, sa.cruise_cells + sb.cruise_cells);
  // The pool camera's fx (626 px) is the smaller: its margin in pixels.
  Layout moved = ring;
  moved.landmarks[0].position_in_station_mm.x() += 30.0;
  EXPECT_EQ(ScoreLayout(*both, moved).symmetry_margin_sigma,
            ScoreLayout(*b, moved).symmetry_margin_sigma);
  EXPECT_FALSE(
      ParseDesignProblem("camera: a.yaml\ncameras: [b.yaml]\nenvelope: e\n" + body,
                         "spec.yaml", {pinhole}, kEnvelope, "", &error));
  EXPECT_NE(error.find("camera: give camera (one file) or cameras"), std::string::npos)
      << error;
}

TEST(LayoutDesign, TheSameSeedGivesTheSameResultOnAnyThreadsAndThroughJson) {
  std::string error;
  const auto problem = Problem(R"(lights: {min: 6, max: 7}
placement: {radius_mm: {min: 400, max: 600}, keep_out: [{centre_mm: [0, -600], radius_mm: 150}]}
min_spacing_mm: 150
constraints: {symmetry_margin_sigma: 2, dead_light_ratio: 3}
search: {seed: 11, starts: 2, iterations: 4, finalists: 2, finalist_trials: 10}
)",
                               &error);
  ASSERT_TRUE(problem) << error;
  DesignOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const DesignResult a = RunLayoutDesign(*problem, one),
                     b = RunLayoutDesign(*problem, two);
  EXPECT_EQ(DesignResultJson(*problem, a), DesignResultJson(*problem, b));
  ASSERT_EQ(a.best_per_count.size(), 2u);
  EXPECT_EQ(a.best_per_count[0].num_lights, 6);
  for (const auto& c : a.ranked) {
    const auto back = ParseDesignCandidateJson(DesignCandidateJson(c), &error);
    ASSERT_TRUE(back) << error;
    EXPECT_EQ(DesignCandidateJson(*back), DesignCandidateJson(c));
    for (const auto& l : c.layout.landmarks)  // outside the keep-out disc
      EXPECT_GE((l.position_in_station_mm.head<2>() - Eigen::Vector2d(0, -600)).norm(),
                150.0 - 0.5);
  }
  // A different seed, a different search.
  auto reseeded = *problem;
  reseeded.spec.seed = 12;
  EXPECT_NE(DesignResultJson(reseeded, RunLayoutDesign(reseeded, one)),
            DesignResultJson(*problem, a));
}

}  // namespace
}  // namespace dockbench::layout

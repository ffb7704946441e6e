// Layout design, the quick part: the spec's bad input, the relabeling
// margin, several cameras, determinism over threads and through JSON. The
// searches with a known answer are design_search_test.cpp (Release only).
#include "dockbench/layout/design.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "design_problems.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/layout/design_json.h"
#include "dockbench/pose/symmetry.h"

namespace dockbench::layout {
namespace {

using design_problems::kEnvelope;
using design_problems::kFixtures;
using design_problems::kRaised;
using design_problems::Problem;
using design_problems::Spec;
using design_problems::Text;
using test_layouts::Load;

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
  EXPECT_FALSE(
      Problem("lights: {min: 4, max: 64}\nplacement: {radius_mm: 5000, "
              "max_height_mm: 10}\nsearch: {starts: 150, iterations: 1000}\n",
              &error));
  EXPECT_NE(error.find("spec.yaml: search: about"), std::string::npos) << error;
  // A start layout larger than a design compares (its relabeling search and
  // dead-light scoring grow with it).
  const std::string big = io::LayoutToYaml(MakeRingLayout(65, 2000.0));
  EXPECT_FALSE(ParseDesignProblem(
      Spec("lights: 8\nplacement: {radius_mm: 600}\nstart_layout: big.yaml\n"),
      "spec.yaml", {Text(kFixtures + "/cameras/pinhole_1280x960_f1000.yaml")}, kEnvelope,
      big, &error));
  EXPECT_NE(error.find("start_layout: 65 lights, more than the 64"), std::string::npos)
      << error;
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
search: {seed: 11, starts: 2, iterations: 2, finalists: 2, finalist_trials: 5}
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

// A Dask worker's candidate JSON comes back through ParseDesignCandidateJson:
// a count that is a float or beyond an int is refused with its field (it was
// cast as it came, undefined behaviour the fuzzers found).
TEST(DesignJson, ACountThatIsNoIntIsRefusedWithItsField) {
  DesignCandidate c;
  c.start_index = 3;
  const std::string good = DesignCandidateJson(c);
  std::string error;
  ASSERT_TRUE(ParseDesignCandidateJson(good, &error)) << error;
  const std::string field = "\"start_index\":3";
  ASSERT_NE(good.find(field), std::string::npos) << good;
  for (const std::string value :
       {"7777777777777777777777777777777777", "2.5", "4294967296", "-3000000000"}) {
    std::string bad = good;
    bad.replace(bad.find(field), field.size(), "\"start_index\":" + value);
    error.clear();
    EXPECT_FALSE(ParseDesignCandidateJson(bad, &error)) << value;
    EXPECT_NE(error.find("design candidate JSON: start_index: "), std::string::npos)
        << value << ": " << error;
  }
}

}  // namespace
}  // namespace dockbench::layout

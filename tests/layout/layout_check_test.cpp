#include <gtest/gtest.h>

#include <cmath>

#include "dockbench/io/layout_io.h"
#include "dockbench/layout/check.h"
#include "dockbench/layout/detectability.h"
#include "dockbench/layout/envelope.h"
#include "dockbench/layout/symmetry.h"
#include "dockbench/pose/layout.h"

namespace dockbench::layout {
namespace {

const std::string kFixtures = DOCKBENCH_FIXTURES_DIR;

Layout Load(const std::string& name) {
  std::string error;
  auto l = io::ReadLayoutFile(kFixtures + "/layouts/" + name, &error);
  EXPECT_TRUE(l) << error;
  return *l;
}

Envelope OneCell(double distance_m, double sigma_px, int trials) {
  Envelope e;
  e.distances_m = {distance_m};
  e.bearings_deg = {10.0};
  e.elevations_deg = {5.0};
  e.pixel_sigma_px = sigma_px;
  e.trials_per_cell = trials;
  e.water = {{"clear", 0.05}};
  return e;
}

TEST(LayoutSymmetry, RingIsAmbiguousUntilALightIsDistinguished) {
  const SymmetryReport ring = FindLayoutSymmetries(Load("paper_ring8.yaml"), 1.0);
  EXPECT_EQ(ring.symmetries.size(), 7u);  // rotations by k * 45 deg about the axis
  EXPECT_TRUE(ring.correspondence_ambiguous);
  const SymmetryReport marked =
      FindLayoutSymmetries(Load("ring8_distinguished.yaml"), 1.0);
  EXPECT_EQ(marked.symmetries.size(), 7u);
  EXPECT_EQ(marked.surviving, 0);
  EXPECT_FALSE(marked.correspondence_ambiguous);
  EXPECT_NE(marked.explanation.find("broken by the lights' attributes"),
            std::string::npos);
  const SymmetryReport mast = FindLayoutSymmetries(Load("ring8_plus_offplane.yaml"), 1.0);
  EXPECT_TRUE(mast.symmetries.empty());
  EXPECT_FALSE(mast.correspondence_ambiguous);
  EXPECT_EQ(FindLayoutSymmetries(Load("ring4.yaml"), 1.0).surviving, 3);
  EXPECT_EQ(FindLayoutSymmetries(Load("ring12.yaml"), 1.0).surviving, 11);
  EXPECT_EQ(FindLayoutSymmetries(Load("two_depths.yaml"), 1.0).surviving, 3);
}

TEST(LayoutSymmetry, NearSymmetryWithinTolerance) {
  // The donn_light spacing (alternating 36 / 54 deg gaps) is 4-fold exactly,
  // and 8-fold only for a tolerance above the 9 deg offset of its lights.
  Layout l;
  l.name = "donn";
  const double angles[8] = {27, 63, 117, 153, 207, 243, 297, 333};
  for (int k = 0; k < 8; ++k) {
    Landmark m;
    m.id = k;
    m.position_in_station_mm = {600 * std::cos(angles[k] * M_PI / 180),
                                600 * std::sin(angles[k] * M_PI / 180), 0};
    l.landmarks.push_back(m);
  }
  EXPECT_EQ(FindLayoutSymmetries(l, 1.0).surviving, 3);
  // 9 deg on a 600 mm radius is 94 mm of chord.
  EXPECT_EQ(FindLayoutSymmetries(l, 100.0).surviving, 7);
}

// The pool station's drawing (fixtures/layouts/donn_pool_station_drawing.yaml):
// lights 1-8 on 1061 mm at the drawn angles, 4-fold symmetric (quarter and
// half turns about the axis), and the symmetries named by the layout's ids.
TEST(LayoutSymmetry, PoolStationDrawingIsFourFold) {
  const Layout drawing = Load("donn_pool_station_drawing.yaml");
  ASSERT_EQ(drawing.landmarks.size(), 8u);
  const double drawn_deg[8] = {63, 27, 333, 297, 243, 207, 153, 117};
  for (int k = 0; k < 8; ++k) {
    const Landmark& m = drawing.landmarks[k];
    EXPECT_EQ(m.id, k + 1);
    EXPECT_NEAR(m.position_in_station_mm.head<2>().norm(), 1061.0, 1e-3);
    // Drawing: counter-clockwise from +x with y up; station: y down.
    const double a =
        std::atan2(-m.position_in_station_mm.y(), m.position_in_station_mm.x()) * 180.0 /
        M_PI;
    EXPECT_NEAR(std::remainder(a - drawn_deg[k], 360.0), 0.0, 1e-4)
        << m.id;  // positions to 1 um
  }
  const SymmetryReport s = FindLayoutSymmetries(drawing, 1.0);
  EXPECT_EQ(s.surviving, 3);
  EXPECT_TRUE(s.correspondence_ambiguous);
  ASSERT_EQ(s.light_ids.size(), 8u);
  EXPECT_EQ(s.light_ids.front(), 1);
  for (const auto& sym : s.symmetries)
    EXPECT_TRUE(std::abs(sym.angle_deg - 90.0) < 1e-3 ||
                std::abs(sym.angle_deg - 180.0) < 1e-3)
        << sym.angle_deg;
}

TEST(Detectability, HandComputedFrontalRing) {
  const CameraModel camera = MakePinholeCamera(1000.0, 1280, 960);
  const Layout ring = MakePaperStationLayout();
  Envelope e = OneCell(5.0, 1.0, 1);
  const Rigid3d pose = CellCamFromStation(5.0, 0.0, 0.0);
  EXPECT_TRUE(pose.translation.isApprox(Eigen::Vector3d(0, 0, 5000)));
  const Detectability d = EvaluateDetectability(camera, ring, pose, e, e.water[0]);
  // Neighbours 2 R sin(22.5 deg) = 459.2 mm apart at 5 m: 91.85 px.
  EXPECT_NEAR(d.min_separation_px, 1000.0 * 2 * 600 * std::sin(M_PI / 8) / 5000.0, 1e-6);
  // A 30 mm light at sqrt(5000^2 + 600^2) mm: 5.96 px.
  EXPECT_NEAR(d.blob_diameter_px, 1000.0 * 30.0 / std::hypot(5000.0, 600.0), 1e-9);
  EXPECT_EQ(d.in_image, 8);
  EXPECT_EQ(d.facing, 8);
  EXPECT_TRUE(d.all_usable());
  // At 1 m the lights at +-90 deg (600 px above and below the centre) leave
  // the 960-px-high image; the ones at 45 deg (424 px) stay.
  const Detectability near =
      EvaluateDetectability(camera, ring, CellCamFromStation(1.0, 0, 0), e, e.water[0]);
  EXPECT_EQ(near.in_image, 6);
  EXPECT_FALSE(near.all_usable());
  // 70 deg off the axis, beyond a 60 deg emission half-angle: no light faces the camera.
  const Detectability side = EvaluateDetectability(
      camera, ring, CellCamFromStation(5.0, 70.0, 0), e, e.water[0]);
  EXPECT_EQ(side.facing, 0);
  EXPECT_EQ(side.detected, 0);
}

TEST(Detectability, UsableRangeMeetsTheThreshold) {
  Envelope e = OneCell(5.0, 1.0, 1);
  e.detection_threshold = 1e-3;
  for (double c : {0.0, 0.05, 0.3, 0.8}) {
    const double d = MaxUsableRangeM(e, {"w", c});
    EXPECT_NEAR(ReceivedIrradiance(1.0, c, d), 1e-3, 1e-9) << c;
  }
  // Clear water without attenuation: 1 / d^2 = 1e-3 gives d = sqrt(1000).
  EXPECT_NEAR(MaxUsableRangeM(e, {"vacuum", 0.0}), std::sqrt(1000.0), 1e-6);
  EXPECT_LT(MaxUsableRangeM(e, {"turbid", 0.8}), MaxUsableRangeM(e, {"clear", 0.05}));
}

TEST(LayoutCheck, MonteCarloMatchesTheBoundAtLowNoise) {
  const CameraModel camera = MakePinholeCamera(1000.0, 1280, 960);
  for (const char* name : {"paper_ring8.yaml", "two_depths.yaml"}) {
    const LayoutCheckResult r =
        RunLayoutCheck(Load(name), camera, OneCell(3.0, 0.3, 500));
    ASSERT_EQ(r.cells.size(), 1u);
    const CellResult& c = r.cells[0];
    EXPECT_EQ(c.solved, 500);
    EXPECT_NEAR(c.rotation_rms_deg / c.crlb_rotation_deg, 1.0, 0.1) << name;
    EXPECT_NEAR(c.position_rms_mm / c.crlb_position_mm, 1.0, 0.1) << name;
    EXPECT_TRUE(c.linearisation_holds) << name;
    EXPECT_EQ(c.gross_rate, 0.0);
  }
}

TEST(LayoutCheck, OutOfPlaneLightRemovesTheFarRangeAmbiguity) {
  const CameraModel camera = MakePinholeCamera(1000.0, 1280, 960);
  Envelope e = OneCell(15.0, 1.0, 300);
  const CellResult ring = RunLayoutCheck(Load("paper_ring8.yaml"), camera, e).cells[0];
  const CellResult mast =
      RunLayoutCheck(Load("ring8_plus_offplane.yaml"), camera, e).cells[0];
  EXPECT_GT(ring.gross_rate, 0.05);
  EXPECT_LT(mast.gross_rate, 0.5 * ring.gross_rate);
  EXPECT_LT(mast.crlb_rotation_deg, ring.crlb_rotation_deg);
  EXPECT_FALSE(ring.linearisation_holds);
}

TEST(LayoutCheck, SameForAnyThreadCountAndVerdictFollowsRequirements) {
  const CameraModel camera = MakePinholeCamera(1000.0, 1280, 960);
  Envelope e = OneCell(4.0, 1.0, 40);
  e.distances_m = {3.0, 6.0, 9.0};
  e.bearings_deg = {-20, 0, 20};
  e.requirements = {{0.0, 6.0, 1e6, 1e6, 0.95}, {0.0, 9.0, 1e6, 0.01, 0.95}};
  LayoutCheckOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const LayoutCheckResult a = RunLayoutCheck(Load("paper_ring8.yaml"), camera, e, one);
  const LayoutCheckResult b = RunLayoutCheck(Load("paper_ring8.yaml"), camera, e, two);
  ASSERT_EQ(a.cells.size(), 9u);
  for (std::size_t i = 0; i < a.cells.size(); ++i) {
    EXPECT_EQ(a.cells[i].rotation_rms_deg, b.cells[i].rotation_rms_deg);
    EXPECT_EQ(a.cells[i].position_p95_mm, b.cells[i].position_p95_mm);
  }
  // The second requirement (0.01 deg) cannot be met: every cell up to 9 m fails it.
  EXPECT_FALSE(a.pass);
  EXPECT_EQ(a.failures.size(), 9u);
  for (const auto& f : a.failures) EXPECT_EQ(f.rfind("requirement 2", 0), 0u) << f;
}

TEST(Envelope, BadFilesNameTheField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"bearings_deg: [0]", "distances_m: missing"},
      {"distances_m: []", "distances_m: the envelope is empty"},
      {"distances_m: [5, -1]", "distances must be positive"},
      {"distances_m: {min: 5, max: 1, count: 3}", "max is below min"},
      {"distances_m: [5]\nbearings_deg: [95]", "bearings_deg"},
      {"distances_m: [5]\nwater: [{name: mud, attenuation_per_m: 40}]",
       "water[0].attenuation_per_m: not physical"},
      {"distances_m: [5]\nwater: [{name: mud, attenuation_per_m: -1}]", "not physical"},
      {"distances_m: [5]\npixel_sigma_px: 0", "pixel_sigma_px: must be positive"},
      {"distances_m: [5]\nrequirements: [{range_m: 5}]",
       "requirements[0].max_position_error_mm: missing"},
      {"distances_m: [5]\nrequirements: [{range_m: 5, max_position_error_mm: 1, "
       "max_rotation_error_deg: 1, confidence: 2}]",
       "confidence: must be in (0, 1)"},
      {"distances_m: [5", "malformed YAML"},
      {"distance_m: [5]", "distance_m: unknown field"},
      {"distances_m: [5]\nlight: {diameter: 3}", "light.diameter: unknown field"},
      {"distances_m: [1e6]", "distances above 10 km"},
      {"distances_m: {min: 1, max: 5, count: 100000}", "count: must be in [1, 1000]"},
  };
  for (const auto& [text, expected] : cases) {
    std::string error;
    EXPECT_FALSE(ParseEnvelopeYaml(text, "env.yaml", &error)) << text;
    EXPECT_NE(error.find("env.yaml"), std::string::npos) << error;
    EXPECT_NE(error.find(expected), std::string::npos)
        << "'" << error << "' lacks '" << expected << "'";
  }
  std::string error;
  const auto ok = ReadEnvelopeFile(kFixtures + "/layouts/envelope_approach.yaml", &error);
  ASSERT_TRUE(ok) << error;
  EXPECT_EQ(ok->NumCells(), 15 * 5 * 3);
  EXPECT_EQ(ok->requirements.size(), 2u);
}

}  // namespace
}  // namespace dockbench::layout

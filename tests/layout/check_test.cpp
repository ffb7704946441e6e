// The per-cell layout check (layout/check.h): its Monte Carlo against the
// bound, what an out-of-plane light changes, determinism and the verdict.
#include "dockbench/layout/check.h"

#include <gtest/gtest.h>

#include "test_layouts.h"

namespace dockbench::layout {
namespace {

using test_layouts::Load;
using test_layouts::OneCell;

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

}  // namespace
}  // namespace dockbench::layout

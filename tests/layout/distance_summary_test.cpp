// The per-distance table of the layout reports and of the Python module's
// compare_layouts, on cells whose means are worked out by hand.
#include "dockbench/layout/distance_summary.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dockbench::layout {
namespace {

CellResult Cell(double distance_m, int solved, double rotation_rms_deg,
                double position_rms_mm, double gross_rate, double separation_px,
                double blob_px, bool usable) {
  CellResult c;
  c.distance_m = distance_m;
  c.trials = 10;
  c.solved = solved;
  c.crlb_rotation_deg = rotation_rms_deg / 2;
  c.rotation_rms_deg = rotation_rms_deg;
  c.crlb_position_mm = position_rms_mm / 2;
  c.position_rms_mm = position_rms_mm;
  c.gross_rate = gross_rate;
  c.linearisation_holds = solved > 0;
  c.detectability.num_lights = 8;
  c.detectability.detected = usable ? 8 : 5;
  c.detectability.separable = true;
  c.detectability.min_separation_px = separation_px;
  c.detectability.blob_diameter_px = blob_px;
  return c;
}

TEST(DistanceSummary, MeansOverTheSolvedCellsOfEachDistanceInAscendingOrder) {
  LayoutCheckResult r;
  r.cells = {Cell(10.0, 10, 0.4, 80.0, 0.1, 12.0, 3.0, true),
             Cell(3.0, 10, 0.1, 10.0, 0.0, 90.0, 9.0, true),
             Cell(10.0, 8, 0.8, 120.0, 0.3, 10.0, 3.5, false),
             // Solved nothing: counted among the cells, not in the means.
             Cell(10.0, 0, 99.0, 9999.0, 1.0, 8.0, 2.0, false)};
  r.cells[1].gross_rate_with_prior = 0.5;
  const auto rows = SummarizeByDistance(r);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].distance_m, 3.0);
  EXPECT_EQ(rows[0].cells, 1);
  EXPECT_DOUBLE_EQ(rows[0].gross_rate_with_prior, 0.5);
  const DistanceSummary& far = rows[1];
  EXPECT_EQ(far.distance_m, 10.0);
  EXPECT_EQ(far.cells, 3);
  EXPECT_EQ(far.solved_cells, 2);
  EXPECT_DOUBLE_EQ(far.rotation_rms_deg, 0.6);
  EXPECT_DOUBLE_EQ(far.crlb_rotation_deg, 0.3);
  EXPECT_DOUBLE_EQ(far.position_rms_mm, 100.0);
  EXPECT_DOUBLE_EQ(far.crlb_position_mm, 50.0);
  EXPECT_DOUBLE_EQ(far.gross_rate, 0.2);
  EXPECT_TRUE(std::isnan(far.gross_rate_with_prior));  // no cell ran the prior
  EXPECT_EQ(far.min_separation_px, 8.0);               // over every cell, solved or not
  EXPECT_EQ(far.max_blob_diameter_px, 3.5);
  EXPECT_EQ(far.usable_cells, 1);
  EXPECT_EQ(far.linearised_cells, 2);
}

TEST(DistanceSummary, ADistanceWithoutASolvedCellHasNaNMeans) {
  LayoutCheckResult r;
  r.cells = {Cell(1.0, 0, 1.0, 1.0, 0.0, 500.0, 40.0, false)};
  const auto rows = SummarizeByDistance(r);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].solved_cells, 0);
  EXPECT_TRUE(std::isnan(rows[0].rotation_rms_deg));
  EXPECT_TRUE(std::isnan(rows[0].position_rms_mm));
  EXPECT_TRUE(std::isnan(rows[0].gross_rate));
  EXPECT_TRUE(SummarizeByDistance(LayoutCheckResult{}).empty());
}

}  // namespace
}  // namespace dockbench::layout

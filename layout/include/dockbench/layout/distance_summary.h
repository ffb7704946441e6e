// A layout check's cells summarised per distance, as the report's tables and
// `dockbench layout compare` give them: means over the bearings and
// elevations of one distance.
#pragma once

#include <vector>

#include "dockbench/layout/check.h"

namespace dockbench::layout {

struct DistanceSummary {
  double distance_m = 0.0;
  // Means over the cells of the distance that solved at least one trial
  // (NaN when none did, e.g. lights outside the image at close range).
  double crlb_rotation_deg = 0.0, rotation_rms_deg = 0.0;
  double crlb_position_mm = 0.0, position_rms_mm = 0.0;
  double gross_rate = 0.0;
  // Over the cells that ran the attitude-prior trials; NaN when none did.
  double gross_rate_with_prior = 0.0;
  // Over every cell of the distance.
  double min_separation_px = 1e300, max_blob_diameter_px = 0.0;
  int cells = 0, solved_cells = 0, prior_cells = 0;
  int usable_cells = 0;      // every light detectable and separable
  int linearised_cells = 0;  // the bound's linearisation holds
};

// Ascending distance.
std::vector<DistanceSummary> SummarizeByDistance(const LayoutCheckResult& result);

}  // namespace dockbench::layout

#include "dockbench/layout/distance_summary.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace dockbench::layout {

std::vector<DistanceSummary> SummarizeByDistance(const LayoutCheckResult& r) {
  std::map<double, DistanceSummary> rows;
  for (const auto& c : r.cells) {
    DistanceSummary& d = rows[c.distance_m];
    d.distance_m = c.distance_m;
    ++d.cells;
    d.min_separation_px =
        std::min(d.min_separation_px, c.detectability.min_separation_px);
    d.max_blob_diameter_px =
        std::max(d.max_blob_diameter_px, c.detectability.blob_diameter_px);
    d.usable_cells += c.detectability.all_usable();
    d.linearised_cells += c.linearisation_holds;
    if (c.solved == 0) continue;
    ++d.solved_cells;
    d.crlb_rotation_deg += c.crlb_rotation_deg;
    d.rotation_rms_deg += c.rotation_rms_deg;
    d.crlb_position_mm += c.crlb_position_mm;
    d.position_rms_mm += c.position_rms_mm;
    d.gross_rate += c.gross_rate;
    if (c.gross_rate_with_prior >= 0.0 && std::isfinite(c.gross_rate_with_prior)) {
      d.gross_rate_with_prior += c.gross_rate_with_prior;
      ++d.prior_cells;
    }
  }
  std::vector<DistanceSummary> out;
  for (auto& [distance, d] : rows) {
    for (double* v : {&d.crlb_rotation_deg, &d.rotation_rms_deg, &d.crlb_position_mm,
                      &d.position_rms_mm, &d.gross_rate})
      *v = d.solved_cells ? *v / d.solved_cells : std::nan("");
    d.gross_rate_with_prior =
        d.prior_cells ? d.gross_rate_with_prior / d.prior_cells : std::nan("");
    out.push_back(d);
  }
  return out;
}

}  // namespace dockbench::layout

#include <algorithm>
#include <cmath>
#include <sstream>

#include "design_cells.h"
#include "design_placement.h"
#include "dockbench/io/report_format.h"
#include "dockbench/layout/design.h"
#include "dockbench/pose/symmetry.h"

namespace dockbench::layout {
namespace {

std::string Fmt(double v, int digits) { return io::report_format::Fixed(v, digits); }

void Judge(const DesignSpec& spec, DesignScore* s) {
  s->violations.clear();
  if (s->placement_violation_mm > internal::kPlacementToleranceMm)
    s->violations.push_back("placement or spacing off by " +
                            Fmt(s->placement_violation_mm, 1) + " mm in all");
  if (!std::isfinite(s->objective))
    s->violations.push_back(std::string(DesignObjectiveName(spec.objective)) +
                            " infinite: over 5 % of the cells have fewer than 4 lights "
                            "or no bound");
  if (s->symmetry_margin_sigma < spec.min_symmetry_margin_sigma)
    s->violations.push_back("symmetry margin " + Fmt(s->symmetry_margin_sigma, 2) +
                            " sigma < " + Fmt(spec.min_symmetry_margin_sigma, 2));
  if (s->final_coverage < spec.min_final_approach_coverage)
    s->violations.push_back("final-approach coverage " + Fmt(s->final_coverage, 3) +
                            " < " + Fmt(spec.min_final_approach_coverage, 3));
  if (spec.max_dead_light_ratio > 0.0 &&
      !(s->dead_light_ratio <= spec.max_dead_light_ratio))
    s->violations.push_back("one light dead: objective x" + Fmt(s->dead_light_ratio, 2) +
                            " > x" + Fmt(spec.max_dead_light_ratio, 2));
  s->feasible = s->violations.empty();
}

}  // namespace

DesignScore ScoreLayout(const DesignProblem& problem, const Layout& layout) {
  DesignScore s;
  const std::vector<internal::DesignCells> cameras =
      internal::CellsOfEveryCamera(problem);
  s.objective =
      internal::WorstObjective(cameras, layout, &s.rotation_p95_deg, &s.position_p95_mm);
  for (const auto& cells : cameras) {
    s.cruise_cells += cells.cruise_count();
    for (int c = 0; c < cells.size(); ++c) {
      if (cells.cruise(c)) continue;
      ++s.final_cells;
      s.final_covered += cells.Bound(layout, c).valid;
    }
  }
  s.final_coverage = s.final_cells ? double(s.final_covered) / s.final_cells : 1.0;
  const RelabelingMargin m = NearestRelabeling(layout, problem.spec.colour_is_cue);
  s.symmetry_margin_mm = m.margin_mm;
  s.symmetry_margin_sigma = m.margin_mm * internal::SmallestFocalPx(problem) /
                            cameras.front().farthest_mm() /
                            problem.envelope.pixel_sigma_px;
  s.dead_light_ratio = std::numeric_limits<double>::infinity();
  if (layout.landmarks.size() > 4) {
    double worst = -1.0;
    for (std::size_t k = 0; k < layout.landmarks.size(); ++k) {
      Layout dead = layout;
      dead.landmarks.erase(dead.landmarks.begin() + k);
      const double o = internal::WorstObjective(cameras, dead);
      if (o > worst) worst = o, s.dead_light_id = layout.landmarks[k].id;
    }
    s.dead_light_objective = worst;
    s.dead_light_ratio = worst / s.objective;
  }
  s.placement_violation_mm = internal::LayoutPlacementViolationMm(problem.spec, layout);
  Judge(problem.spec, &s);
  return s;
}

}  // namespace dockbench::layout

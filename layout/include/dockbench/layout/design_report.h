// Report folder of `dockbench layout design`:
//   report.md       the problem, the budget and seed, the ranked candidates,
//                   best beside the start layout, best per number of lights
//   candidates.csv  one row per candidate;  design.json every figure
//   best.yaml       the best layout, a layout file the pose tools take
//   drawing.svg     the start layout and the best, seen from the approach
//   check/          layout check's report (compare, with the start) of the best,
//                   through the first camera; check-camera2/ ... the others
#pragma once

#include <string>
#include <vector>

#include "dockbench/layout/design.h"
#include "dockbench/layout/report.h"

namespace dockbench::layout {

// Written into the existing folder `dir` (a command's staging folder);
// `checks[k]` is the best's full layout check through camera k (and the
// start's before it): DesignChecks'.
bool FillDesignReport(const DesignProblem& problem, const DesignResult& result,
                      const std::vector<std::vector<LayoutReportInput>>& checks,
                      const std::string& dir, bool plots, std::vector<std::string>* notes,
                      std::string* error);

// The best's full layout check through each camera, the start layout's
// before it when the spec gives one, with the envelope's own trials.
std::vector<std::vector<LayoutReportInput>> DesignChecks(const DesignProblem& problem,
                                                         const DesignResult& result,
                                                         int threads);

// "check" for the first camera, "check-camera2" ... for the others.
std::string CheckFolderName(int camera);

// The drawing alone (SVG text): each layout's lights, ids and colours, the
// placement's circles and keep-out zones, side by side.
std::string DesignDrawingSvg(const DesignProblem& problem,
                             const std::vector<const Layout*>& layouts);

}  // namespace dockbench::layout

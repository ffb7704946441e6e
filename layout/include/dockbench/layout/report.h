// Report folder of `dockbench layout check` (one layout) and
// `dockbench layout compare` (several, side by side):
//   report.md   verdict, symmetry, usable range, per-distance summary, failing cells
//   report.json every figure;  cells.csv one row per (layout, cell)
//   plots/      rotation error against distance per layout (Monte Carlo and
//               bound), heat map over bearing and distance, minimum light
//               separation against distance; PNG and SVG when gnuplot is present
// Assembled beside out_dir and renamed into place, so nothing partial is left.
#pragma once

#include <string>
#include <vector>

#include "dockbench/layout/check.h"
#include "dockbench/layout/envelope.h"

namespace dockbench::layout {

struct LayoutReportInput {
  std::string layout_path;
  LayoutCheckResult result;
};

// The report's files, written into the existing folder `dir` (a command's
// OutputSet staging folder).
bool FillLayoutReport(const std::vector<LayoutReportInput>& layouts,
                      const Envelope& envelope, const std::string& camera_path,
                      const std::string& envelope_path, const std::string& dir,
                      bool plots, std::vector<std::string>* notes, std::string* error);
// The same as one output folder under OutputSet's rules.
bool WriteLayoutReport(const std::vector<LayoutReportInput>& layouts,
                       const Envelope& envelope, const std::string& camera_path,
                       const std::string& envelope_path, const std::string& out_dir,
                       bool plots, std::vector<std::string>* notes, std::string* error);

}  // namespace dockbench::layout

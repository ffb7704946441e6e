// Writes a ground study's report folder:
//   report.md    paper-style table, the paper's metric, per-trial statistics,
//                predicted vs observed spread, boresight
//   summary.json every summary number;  summary.csv one row per (level, case)
//   trials.csv   every trial;           table.tex the paper-style table
//   plots/       error against sigma per case and error histograms, PNG and
//                SVG, when gnuplot is on the PATH
// The folder is assembled next to out_dir and renamed into place at the end,
// so a failed run leaves no partial report. Output is byte-identical for the
// same study and seed, whatever the thread count.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dockbench/groundtest/runner.h"
#include "dockbench/groundtest/study.h"

namespace dockbench::groundtest {

struct ReportOptions {
  bool plots = true;
  std::string gnuplot = "gnuplot";
};

// Runs the study and writes its report into the existing folder `dir` (a
// command's OutputSet staging folder), streaming every trial to trials.csv
// as it is solved: memory does not hold the trials (docs/groundtest.md
// states what it holds). nullopt and *error when a file cannot be written.
std::optional<GroundStudyResult> RunGroundStudyReport(
    const Study& study, GroundRunOptions run, const std::string& dir,
    const ReportOptions& options, std::vector<std::string>* notes, std::string* error);
// The report's files, written into the existing folder `dir`, for a result
// run with GroundRunOptions::keep_trials (or into a folder whose trials.csv
// was streamed already).
bool FillGroundStudyReport(const Study& study, const GroundStudyResult& result,
                           const std::string& dir, const ReportOptions& options,
                           std::vector<std::string>* notes, std::string* error);
// FillGroundStudyReport as one output folder under OutputSet's rules.
bool WriteGroundStudyReport(const Study& study, const GroundStudyResult& result,
                            const std::string& out_dir, const ReportOptions& options,
                            std::vector<std::string>* notes, std::string* error);

}  // namespace dockbench::groundtest

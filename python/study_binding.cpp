// The studies from Python: `check_layout` and `compare_layouts` (`dockbench
// layout check/compare`), `run_ground_study` and `run_ground_study_cases`
// (`dockbench groundtest`), their results as dicts of arrays.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "binding.h"
#include "dockbench/groundtest/runner.h"
#include "dockbench/groundtest/study.h"
#include "dockbench/io/file_util.h"
#include "dockbench/layout/check.h"
#include "dockbench/layout/distance_summary.h"
#include "dockbench/layout/envelope.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/euler.h"
#include "dockbench/pose/layout.h"
#include "dockbench/workflow/study_request.h"
#include "option_keywords.h"

using namespace pybind11::literals;

namespace dockbench::python {
namespace {

py::dict DistributionDict(const groundtest::Distribution& d) {
  return py::dict("count"_a = d.count, "mean"_a = d.mean, "median"_a = d.median,
                  "p95"_a = d.p95, "max"_a = d.max);
}

// The command line's bound on --threads, for the cases' study (which has
// no file to override).
void CheckThreads(int threads) {
  if (threads < 0 || threads > workflow::kMaxStudyThreads)
    Fail("threads: must be in [0, 1024] (0: all cores)");
}

py::dict StudyDict(const groundtest::Study& study, int threads);

// The ground study of a study file, with the command's overrides
// (GroundStudyOverrideTable); the summary per level as dicts and every trial
// as arrays [level, case, trial].
py::dict RunGroundStudyFile(const std::string& path, const py::kwargs& kwargs) {
  workflow::GroundStudyOverrides overrides;
  ApplyKeywords(workflow::GroundStudyOverrideTable(), ~0u, kwargs, "run_ground_study",
                &overrides);
  std::string error;
  auto study = groundtest::ReadStudyFile(path, &error);
  if (!study) Fail(error);
  if (!overrides.ApplyTo(&*study, true, &error)) Fail(error);
  return StudyDict(*study, overrides.threads);
}

// The study of in-memory cases: dicts with id, pixels_px (N, 2) of every
// light in layout order, R_cam_station and t_cam_station_mm (the truth).
py::dict RunGroundStudyCases(const CameraModel& camera, const Layout& layout,
                             const py::sequence& cases,
                             const std::vector<double>& noise_levels_px, int trials,
                             std::uint64_t seed, const std::string& solver,
                             bool opencv_refine_lm, double ambiguity_cost_ratio,
                             int threads) {
  groundtest::Study study;
  study.path = "cases";
  study.camera = camera;
  study.layout = layout;
  const std::optional<groundtest::StudySolver> study_solver =
      groundtest::ParseStudySolver(solver);
  if (!study_solver) Fail("solver: " + groundtest::UnknownStudySolver(solver));
  study.settings = {noise_levels_px, trials,           seed,
                    *study_solver,   opencv_refine_lm, ambiguity_cost_ratio};
  if (py::len(cases) > 1000000) Fail("cases: more than 1e6 cases");
  for (std::size_t i = 0; i < py::len(cases); ++i) {
    const std::string field = "cases[" + std::to_string(i) + "]";
    if (!py::isinstance<py::dict>(cases[i])) Fail(field + ": expected a dict");
    const auto c = py::reinterpret_borrow<py::dict>(cases[i]);
    for (const char* key : {"pixels_px", "R_cam_station", "t_cam_station_mm"})
      if (!c.contains(key)) Fail(field + ": needs '" + key + "'");
    for (const auto& kv : c) {
      const std::string key = py::str(kv.first);
      if (key != "id" && key != "pixels_px" && key != "R_cam_station" &&
          key != "t_cam_station_mm")
        Fail(field + ": unknown key '" + key +
             "' (id, pixels_px, R_cam_station, t_cam_station_mm)");
    }
    groundtest::GroundCase g;
    g.id = c.contains("id") ? std::string(py::str(c["id"])) : std::to_string(i);
    g.pixels_px = Rows<2>(c["pixels_px"], field + ".pixels_px");
    for (const auto& l : layout.landmarks) g.landmark_ids.push_back(l.id);
    const auto R = Rows<3>(c["R_cam_station"], field + ".R_cam_station");
    if (R.size() != 3) Fail(field + ".R_cam_station: expected shape (3, 3)");
    for (int r = 0; r < 3; ++r)
      g.truth_cam_from_station.rotation.row(r) = R[r].transpose();
    g.truth_cam_from_station.translation =
        Vector<3>(c["t_cam_station_mm"], field + ".t_cam_station_mm");
    g.orientation_source = "R_cam_station";
    g.position_source = "t_cam_station_mm";
    study.cases.push_back(std::move(g));
  }
  std::string error;
  if (!groundtest::CheckStudy(study, &error)) Fail(error);
  return StudyDict(study, threads);
}

py::dict StudyDict(const groundtest::Study& study, int threads) {
  CheckThreads(threads);
  groundtest::GroundRunOptions options;
  options.threads = threads;
  options.keep_trials = true;
  groundtest::GroundStudyResult result;
  {
    py::gil_scoped_release release;
    result = groundtest::RunGroundStudy(study, options);
  }
  const auto& s = study.settings;
  const py::ssize_t L = static_cast<py::ssize_t>(result.levels.size());
  const py::ssize_t C = static_cast<py::ssize_t>(study.cases.size());
  const py::ssize_t T = s.trials;
  py::array_t<bool> ok({L, C, T});
  py::array_t<bool> ambiguous({L, C, T});
  py::array_t<double> position_error_mm({L, C, T});
  py::array_t<double> rotation_error_deg({L, C, T});
  py::array_t<double> error6({L, C, T, py::ssize_t{6}});
  auto o = ok.mutable_unchecked<3>();
  auto am = ambiguous.mutable_unchecked<3>();
  auto pe = position_error_mm.mutable_unchecked<3>();
  auto re = rotation_error_deg.mutable_unchecked<3>();
  auto e6 = error6.mutable_unchecked<4>();
  for (py::ssize_t l = 0; l < L; ++l)
    for (py::ssize_t c = 0; c < C; ++c)
      for (py::ssize_t t = 0; t < T; ++t) {
        const groundtest::TrialOutcome& x = result.trials[l][c][t];
        o(l, c, t) = x.ok;
        am(l, c, t) = x.ambiguous;
        pe(l, c, t) = x.ok ? x.position_error_mm : kNaN;
        re(l, c, t) = x.ok ? x.rotation_error_deg : kNaN;
        for (int k = 0; k < 6; ++k) e6(l, c, t, k) = x.ok ? x.error(k) : kNaN;
      }
  py::list levels;
  for (const auto& level : result.levels) {
    levels.append(
        py::dict("sigma_px"_a = level.sigma_px, "trials"_a = level.trials,
                 "failures"_a = level.failures, "ambiguous"_a = level.ambiguous,
                 "paper_orientation_deg"_a = level.paper.orientation_deg,
                 "paper_position_mm"_a = level.paper.position_mm,
                 "rotation_error_deg"_a = DistributionDict(level.rotation_error_deg),
                 "position_error_mm"_a = DistributionDict(level.position_error_mm)));
  }
  py::list case_ids;
  for (const auto& c : study.cases) case_ids.append(c.id);
  return py::dict("seed"_a = s.seed, "solver"_a = groundtest::StudySolverName(s.solver),
                  "trials"_a = s.trials, "noise_levels_px"_a = s.noise_levels_px,
                  "case_ids"_a = case_ids, "levels"_a = levels, "ok"_a = ok,
                  "ambiguous"_a = ambiguous, "position_error_mm"_a = position_error_mm,
                  "rotation_error_deg"_a = rotation_error_deg,
                  "error_ypr_deg_xyz_mm"_a = error6);
}

// An envelope file with the command's overrides (LayoutCheckOverrideTable).
layout::Envelope LoadEnvelope(const std::string& path,
                              const workflow::LayoutCheckOverrides& overrides) {
  std::string error;
  auto envelope = layout::ReadEnvelopeFile(path, &error);
  if (!envelope) Fail(error);
  if (!overrides.ApplyTo(&*envelope, true, &error)) Fail(error);
  return *envelope;
}

workflow::LayoutCheckOverrides OverridesOf(const py::kwargs& kwargs,
                                           const std::string& function) {
  workflow::LayoutCheckOverrides overrides;
  ApplyKeywords(workflow::LayoutCheckOverrideTable(), ~0u, kwargs, function, &overrides);
  return overrides;
}

layout::LayoutCheckResult RunCheck(const CameraModel& camera, const Layout& layout,
                                   const layout::Envelope& envelope, int threads) {
  layout::LayoutCheckOptions options;
  options.threads = threads;
  py::gil_scoped_release release;
  return layout::RunLayoutCheck(layout, camera, envelope, options);
}

// One layout's verdict and per-cell arrays in the envelope's order
// (distance-major, then bearing, then elevation), as cells.csv.
py::dict CheckDict(const layout::LayoutCheckResult& r, const layout::Envelope& envelope) {
  auto column = [&](auto get) { return Column(r.cells, get); };
  using Cell = layout::CellResult;
  // Monte Carlo figures only where some trial was solved, as the report.
  auto solved = [](const Cell& c, double v) { return c.solved > 0 ? v : kNaN; };
  py::dict cells(
      "distance_m"_a = column([](const Cell& c) { return c.distance_m; }),
      "bearing_deg"_a = column([](const Cell& c) { return c.bearing_deg; }),
      "elevation_deg"_a = column([](const Cell& c) { return c.elevation_deg; }),
      "crlb_rotation_deg"_a =
          column([](const Cell& c) { return c.crlb_valid ? c.crlb_rotation_deg : kNaN; }),
      "crlb_position_mm"_a =
          column([](const Cell& c) { return c.crlb_valid ? c.crlb_position_mm : kNaN; }),
      "trials"_a = column([](const Cell& c) { return c.trials; }),
      "solved"_a = column([](const Cell& c) { return c.solved; }),
      "rotation_rms_deg"_a =
          column([&](const Cell& c) { return solved(c, c.rotation_rms_deg); }),
      "rotation_p95_deg"_a =
          column([&](const Cell& c) { return solved(c, c.rotation_p95_deg); }),
      "position_rms_mm"_a =
          column([&](const Cell& c) { return solved(c, c.position_rms_mm); }),
      "position_p95_mm"_a =
          column([&](const Cell& c) { return solved(c, c.position_p95_mm); }),
      "gross_rate"_a = column([&](const Cell& c) { return solved(c, c.gross_rate); }),
      "min_separation_px"_a =
          column([](const Cell& c) { return c.detectability.min_separation_px; }),
      "blob_diameter_px"_a =
          column([](const Cell& c) { return c.detectability.blob_diameter_px; }),
      "usable"_a = column([](const Cell& c) { return c.detectability.all_usable(); }));
  return py::dict("layout"_a = r.layout_name, "num_lights"_a = r.num_lights,
                  "planar"_a = r.planar, "symmetry"_a = r.symmetry.explanation,
                  "max_usable_range_m"_a = r.max_usable_range_m, "pass"_a = r.pass,
                  "failures"_a = r.failures, "seed"_a = envelope.seed,
                  "trials_per_cell"_a = envelope.trials_per_cell, "cells"_a = cells);
}

py::dict CheckLayout(const CameraModel& camera, const Layout& layout,
                     const std::string& envelope_path, const py::kwargs& kwargs) {
  const workflow::LayoutCheckOverrides o = OverridesOf(kwargs, "check_layout");
  const layout::Envelope envelope = LoadEnvelope(envelope_path, o);
  return CheckDict(RunCheck(camera, layout, envelope, o.threads), envelope);
}

// `dockbench layout compare`: every layout over one envelope and seed, and
// the report's per-distance table as arrays, one row per (layout, distance).
py::dict CompareLayouts(const CameraModel& camera, const std::vector<Layout>& layouts,
                        const std::string& envelope_path, const py::kwargs& kwargs) {
  const workflow::LayoutCheckOverrides o = OverridesOf(kwargs, "compare_layouts");
  if (layouts.size() < 2) Fail("layouts: give at least two layouts");
  const layout::Envelope envelope = LoadEnvelope(envelope_path, o);
  py::list checks;
  std::vector<std::string> names;
  std::vector<layout::DistanceSummary> rows;
  for (std::size_t i = 0; i < layouts.size(); ++i) {
    const layout::LayoutCheckResult r = RunCheck(camera, layouts[i], envelope, o.threads);
    checks.append(CheckDict(r, envelope));
    for (const auto& d : layout::SummarizeByDistance(r)) {
      names.push_back(r.layout_name.empty() ? "layout " + std::to_string(i)
                                            : r.layout_name);
      rows.push_back(d);
    }
  }
  auto column = [&](auto get) { return Column(rows, get); };
  using D = layout::DistanceSummary;
  py::dict table(
      "layout"_a = names,
      "distance_m"_a = column([](const D& d) { return d.distance_m; }),
      "rotation_rms_deg"_a = column([](const D& d) { return d.rotation_rms_deg; }),
      "crlb_rotation_deg"_a = column([](const D& d) { return d.crlb_rotation_deg; }),
      "position_rms_mm"_a = column([](const D& d) { return d.position_rms_mm; }),
      "crlb_position_mm"_a = column([](const D& d) { return d.crlb_position_mm; }),
      "gross_rate"_a = column([](const D& d) { return d.gross_rate; }),
      "gross_rate_with_prior"_a =
          column([](const D& d) { return d.gross_rate_with_prior; }),
      "cells"_a = column([](const D& d) { return d.cells; }),
      "usable_cells"_a = column([](const D& d) { return d.usable_cells; }),
      "linearised_cells"_a = column([](const D& d) { return d.linearised_cells; }),
      "min_separation_px"_a = column([](const D& d) { return d.min_separation_px; }),
      "max_blob_diameter_px"_a =
          column([](const D& d) { return d.max_blob_diameter_px; }));
  return py::dict("seed"_a = envelope.seed,
                  "trials_per_cell"_a = envelope.trials_per_cell, "layouts"_a = checks,
                  "by_distance"_a = table);
}

}  // namespace

void BindStudies(py::module_& m) {
  const std::string check_keywords =
      KeywordDoc(workflow::LayoutCheckOverrideTable(), ~0u);
  m.def(
      "check_layout", &CheckLayout, "camera"_a, "layout"_a, "envelope_path"_a,
      ("`dockbench layout check` of one layout over an envelope file, with its "
       "overrides.\n"
       "Returns a dict: layout, num_lights, planar, symmetry (its explanation),\n"
       "max_usable_range_m (per water type), pass, failures, seed, trials_per_cell and\n"
       "'cells': arrays per cell (distance-major, then bearing, then elevation) of\n"
       "distance_m, bearing_deg, elevation_deg, crlb_rotation_deg, crlb_position_mm,\n"
       "trials, solved, rotation_rms_deg, rotation_p95_deg, position_rms_mm,\n"
       "position_p95_mm, gross_rate (NaN where not defined, as 'n/a' in cells.csv).\n"
       "Keywords:\n" +
       check_keywords)
          .c_str());
  m.def("compare_layouts", &CompareLayouts, "camera"_a, "layouts"_a, "envelope_path"_a,
        ("`dockbench layout compare`: two or more layouts over one envelope and seed.\n"
         "Returns a dict: seed, trials_per_cell, 'layouts' (check_layout's dict of\n"
         "each) and 'by_distance', the report's table as arrays with one row per\n"
         "(layout, distance): layout, distance_m, rotation_rms_deg, crlb_rotation_deg,\n"
         "position_rms_mm, crlb_position_mm, gross_rate, gross_rate_with_prior (means\n"
         "over the cells that solved; NaN where none did), cells, usable_cells,\n"
         "linearised_cells, min_separation_px, max_blob_diameter_px.\n"
         "Keywords:\n" +
         check_keywords)
            .c_str());
  m.def(
      "study_options",
      [] {
        return py::dict("run_ground_study"_a = OptionTableList(
                            workflow::GroundStudyOverrideTable(), {{~0u, "study"}}),
                        "check_layout"_a = OptionTableList(
                            workflow::LayoutCheckOverrideTable(), {{~0u, "check"}}));
      },
      "The overrides of `dockbench groundtest` (run_ground_study) and `dockbench\n"
      "layout check|compare` (check_layout, compare_layouts), from the tables both\n"
      "front-ends are made of, as pose_options() lists pose's.");
  m.def("run_ground_study_cases", &RunGroundStudyCases, "camera"_a, "layout"_a, "cases"_a,
        py::kw_only(), "noise_levels_px"_a = std::vector<double>{0.0, 3.0, 5.0},
        "trials"_a = 1000, "seed"_a = 1, "solver"_a = "rpnp+refine",
        "opencv_refine_lm"_a = false, "ambiguity_cost_ratio"_a = 2.0, "threads"_a = 0,
        "The ground study of cases in memory: each a dict with id (optional),\n"
        "pixels_px (N, 2) of every light of the layout in layout order, and the truth\n"
        "R_cam_station (3, 3) and t_cam_station_mm (3,). Settings as a study file's\n"
        "(solver: rpnp, rpnp+refine, opencv-iterative|epnp|sqpnp|ippe). Returns what\n"
        "run_ground_study returns.");
  m.def(
      "run_ground_study", &RunGroundStudyFile, "study_path"_a,
      ("The ground study of a study file (`dockbench groundtest`), with its overrides.\n"
       "Returns a dict: the settings used (seed, solver, trials, noise_levels_px,\n"
       "case_ids), 'levels' (per noise level: failures, the paper's metric, error\n"
       "distributions) and per-trial arrays of shape (levels, cases, trials): ok,\n"
       "ambiguous, position_error_mm, rotation_error_deg (NaN where not ok), and\n"
       "error_ypr_deg_xyz_mm (..., 6). The same seed gives the same arrays.\n"
       "Keywords:\n" +
       KeywordDoc(workflow::GroundStudyOverrideTable(), ~0u))
          .c_str());
}

}  // namespace dockbench::python

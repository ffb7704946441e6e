// The `dockbench` Python module: the libraries' own functions on numpy
// arrays, no shelling out. Frames and units are in the names as in C++
// (R_cam_station, t_cam_station_mm, pixels_px). Every failure the C++ side
// reports as a status or message is a ValueError carrying the same one-line
// message; no input reaches a C++ function unchecked (shapes, finiteness,
// ids), so no call can crash the interpreter.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "binding.h"
#include "dockbench/groundtest/runner.h"
#include "dockbench/groundtest/study.h"
#include "dockbench/io/camera_io.h"
#include "dockbench/io/file_util.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/io/pose_writer.h"
#include "dockbench/layout/check.h"
#include "dockbench/layout/distance_summary.h"
#include "dockbench/layout/envelope.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/estimate.h"
#include "dockbench/pose/euler.h"
#include "dockbench/pose/layout.h"
#include "dockbench/workflow/calib_request.h"
#include "dockbench/workflow/pose_pixels.h"
#include "dockbench/workflow/pose_request.h"
#include "option_keywords.h"

using namespace pybind11::literals;

namespace dockbench::python {
namespace {

using RowsX3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

}  // namespace

PoseResult ResultOf(const io::PoseRecord& r) {
  PoseResult p;
  p.status = r.status;
  p.message = r.message;
  p.solver = r.solver;
  p.ok = r.ok;
  for (const auto& c : r.candidates)
    p.candidates.push_back({c.cam_from_station.rotation, c.cam_from_station.translation,
                            r.has_cost ? c.cost : kNaN, c.rms_px, c.origin});
  if (r.ok && r.covariance && r.covariance->valid) {
    p.covariance = r.covariance->covariance;
    p.ypr_sigma_deg =
        Eigen::Vector3d(r.covariance->yaw_sigma_deg, r.covariance->pitch_sigma_deg,
                        r.covariance->roll_sigma_deg);
    p.position_sigma_mm = r.covariance->position_sigma_mm;
  }
  p.second_to_best_cost_ratio = r.second_to_best_cost_ratio;
  return p;
}

namespace {

io::FrameObservation Frame(const std::string& name, const std::vector<int>& ids,
                           const std::vector<Eigen::Vector2d>& pixels) {
  return io::FrameObservation{name, ids, pixels};
}

std::vector<int> IdsOf(const Layout& layout, const std::optional<std::vector<int>>& ids,
                       std::size_t n) {
  if (ids) {
    if (ids->size() != n)
      Fail("ids: " + std::to_string(ids->size()) + " ids for " + std::to_string(n) +
           " pixels");
    return *ids;
  }
  if (n != layout.landmarks.size())
    Fail("pixels: " + std::to_string(n) + " rows for a layout of " +
         std::to_string(layout.landmarks.size()) + " lights; give ids= to say which");
  std::vector<int> all;
  for (const auto& l : layout.landmarks) all.push_back(l.id);
  return all;
}

// (F, N, 2) pixels of F frames, each of the same ids.
std::vector<io::FrameObservation> FramesOf(const Layout& layout,
                                           const py::object& pixels_px,
                                           const std::optional<std::vector<int>>& ids) {
  RequireReal(pixels_px, "pixels_px");
  const auto a =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(pixels_px);
  if (!a || a.ndim() != 3 || a.shape(2) != 2) Fail("pixels_px: expected shape (F, N, 2)");
  const auto r = a.unchecked<3>();
  const std::vector<int> frame_ids =
      IdsOf(layout, ids, static_cast<std::size_t>(a.shape(1)));
  std::vector<io::FrameObservation> frames;
  for (py::ssize_t f = 0; f < a.shape(0); ++f) {
    std::vector<Eigen::Vector2d> pixels;
    for (py::ssize_t i = 0; i < a.shape(1); ++i) {
      const Eigen::Vector2d p(r(f, i, 0), r(f, i, 1));
      if (!p.allFinite())
        Fail("pixels_px: frame " + std::to_string(f) + " row " + std::to_string(i) +
             " is not finite");
      pixels.push_back(p);
    }
    frames.push_back(Frame(std::to_string(f), frame_ids, pixels));
  }
  return frames;
}

// The options of `dockbench pose --pixels`, from the call's keywords.
workflow::PixelPoseOptions PixelOptionsOf(const py::kwargs& kwargs,
                                          const char* function) {
  workflow::PoseOptions options;
  ApplyKeywords(workflow::PoseOptionTable(), workflow::kLabelledPixels, kwargs, function,
                &options);
  std::string error;
  if (!options.Validate(workflow::kLabelledPixels, true, &error)) Fail(error);
  return workflow::PixelPoseOptionsOf(options);
}

std::vector<PoseResult> PoseFrames(const CameraModel& camera, const Layout& layout,
                                   const std::vector<io::FrameObservation>& frames,
                                   const workflow::PixelPoseOptions& o) {
  std::string error;
  std::optional<std::vector<io::PoseRecord>> records;
  {
    py::gil_scoped_release release;  // the C++ loop touches no Python object
    records = workflow::PosePixelFrames(camera, layout, frames, o, "pixels", "the layout",
                                        &error);
  }
  if (!records) Fail(error);
  std::vector<PoseResult> out;
  for (const auto& r : *records) out.push_back(ResultOf(r));
  return out;
}

py::dict DistributionDict(const groundtest::Distribution& d) {
  return py::dict("count"_a = d.count, "mean"_a = d.mean, "median"_a = d.median,
                  "p95"_a = d.p95, "max"_a = d.max);
}

// The command line's bound on --threads.
void CheckThreads(int threads) {
  if (threads < 0 || threads > 1024) Fail("threads: must be in [0, 1024] (0: all cores)");
}

py::dict StudyDict(const groundtest::Study& study, int threads);

// The ground study of a study file, with the command's overrides; the
// summary per level as dicts and every trial as arrays [level, case, trial].
py::dict RunGroundStudyFile(const std::string& path, std::optional<int> trials,
                            std::optional<std::uint64_t> seed,
                            std::optional<std::vector<double>> noise_levels_px,
                            int threads) {
  std::string error;
  auto study = groundtest::ReadStudyFile(path, &error);
  if (!study) Fail(error);
  if (trials) {
    if (*trials < 1) Fail("trials: must be >= 1");
    study->settings.trials = *trials;
  }
  if (seed) study->settings.seed = *seed;
  if (noise_levels_px) {
    if (noise_levels_px->empty()) Fail("noise_levels_px: give at least one level");
    for (double s : *noise_levels_px)
      if (!(s >= 0.0 && std::isfinite(s))) Fail("noise_levels_px: levels must be >= 0");
    study->settings.noise_levels_px = *noise_levels_px;
  }
  if (!groundtest::CheckStudySize(*study, &error)) Fail(error);
  return StudyDict(*study, threads);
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
  study.settings = {noise_levels_px, trials,           seed,
                    solver,          opencv_refine_lm, ambiguity_cost_ratio};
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
  return py::dict("seed"_a = s.seed, "solver"_a = s.solver, "trials"_a = s.trials,
                  "noise_levels_px"_a = s.noise_levels_px, "case_ids"_a = case_ids,
                  "levels"_a = levels, "ok"_a = ok, "ambiguous"_a = ambiguous,
                  "position_error_mm"_a = position_error_mm,
                  "rotation_error_deg"_a = rotation_error_deg,
                  "error_ypr_deg_xyz_mm"_a = error6);
}

// A camera from its 3 x 3 matrix K (fx, skew, cx; 0, fy, cy; 0, 0, 1) and
// OpenCV's coefficients.
CameraModel CameraFromMatrix(const py::object& K, int width_px, int height_px,
                             const std::optional<std::vector<double>>& distortion,
                             const std::string& model, const std::string& name) {
  const auto rows = Rows<3>(K, "K");
  if (rows.size() != 3) Fail("K: expected shape (3, 3)");
  if (rows[1](0) != 0.0 || rows[2](0) != 0.0 || rows[2](1) != 0.0 || rows[2](2) != 1.0)
    Fail("K: expected [[fx, skew, cx], [0, fy, cy], [0, 0, 1]]");
  CameraModel c;
  c.name = name;
  c.width_px = width_px;
  c.height_px = height_px;
  c.fx_px = rows[0](0);
  c.skew_px = rows[0](1);
  c.cx_px = rows[0](2);
  c.fy_px = rows[1](1);
  c.cy_px = rows[1](2);
  const std::vector<double> k = distortion.value_or(std::vector<double>{});
  if (model == "radtan") {
    if (k.size() > 8)
      Fail("distortion: radtan has at most 8 coefficients (k1 k2 p1 p2 k3 k4 k5 k6)");
    c.distortion_model = k.empty() ? DistortionModel::kNone : DistortionModel::kRadTan;
  } else if (model == "fisheye") {
    if (k.size() != 4) Fail("distortion: fisheye has 4 coefficients (k1 k2 k3 k4)");
    c.distortion_model = DistortionModel::kFisheye;
  } else {
    Fail("model: unknown model '" + model + "' (radtan, fisheye)");
  }
  for (std::size_t i = 0; i < k.size(); ++i) {
    if (!std::isfinite(k[i]))
      Fail("distortion: coefficient " + std::to_string(i) + " is not finite");
    c.distortion[i] = k[i];
  }
  c.num_distortion = static_cast<int>(k.size());
  std::string error;
  if (!c.Validate(&error)) Fail("camera: " + error);
  return c;
}

// A copy of the camera looking through the port; source names it in errors.
CameraModel BehindPort(const CameraModel& camera, const io::PortDescription& port,
                       const std::string& source) {
  CameraModel out = camera;
  port.ApplyTo(&out);
  std::string error;
  if (!out.Validate(&error)) Fail(source + ": " + error);
  return out;
}

// Writes text the module produced to a file, atomically, under the command
// line's rules (io/output_set.h): an existing file is replaced when
// dockbench wrote it or with overwrite=True.
void SaveText(const std::string& path, const std::string& text, bool overwrite) {
  std::string error;
  if (!io::WriteFileAtomically(path, text, &error, overwrite, "overwrite=True"))
    Fail(error);
}

// An envelope file with the command's overrides.
layout::Envelope LoadEnvelope(const std::string& path, std::optional<int> trials,
                              std::optional<std::uint64_t> seed, int threads) {
  std::string error;
  auto envelope = layout::ReadEnvelopeFile(path, &error);
  if (!envelope) Fail(error);
  if (trials) {
    if (*trials < 1) Fail("trials: must be >= 1");
    envelope->trials_per_cell = *trials;
  }
  if (seed) envelope->seed = *seed;
  CheckThreads(threads);
  if (!envelope->CheckSize(&error)) Fail(error);
  return *envelope;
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
                     const std::string& envelope_path, std::optional<int> trials,
                     std::optional<std::uint64_t> seed, int threads) {
  const layout::Envelope envelope = LoadEnvelope(envelope_path, trials, seed, threads);
  return CheckDict(RunCheck(camera, layout, envelope, threads), envelope);
}

// `dockbench layout compare`: every layout over one envelope and seed, and
// the report's per-distance table as arrays, one row per (layout, distance).
py::dict CompareLayouts(const CameraModel& camera, const std::vector<Layout>& layouts,
                        const std::string& envelope_path, std::optional<int> trials,
                        std::optional<std::uint64_t> seed, int threads) {
  if (layouts.size() < 2) Fail("layouts: give at least two layouts");
  const layout::Envelope envelope = LoadEnvelope(envelope_path, trials, seed, threads);
  py::list checks;
  std::vector<std::string> names;
  std::vector<layout::DistanceSummary> rows;
  for (std::size_t i = 0; i < layouts.size(); ++i) {
    const layout::LayoutCheckResult r = RunCheck(camera, layouts[i], envelope, threads);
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
}  // namespace dockbench::python

PYBIND11_MODULE(dockbench, m) {
  using namespace dockbench;
  using namespace dockbench::python;
  m.doc() =
      "dockbench: pose of a docking station from its lights, calibration and studies.\n"
      "Frames and units are in the names: R_cam_station and t_cam_station_mm map "
      "station\n"
      "points (mm) into the camera frame (x right, y down, z forward); pixels_px are\n"
      "(u, v) with the origin at the top-left pixel's centre.";

  py::class_<CameraModel>(m, "Camera", "A camera's intrinsics, distortion and port.")
      .def_static(
          "load",
          [](const std::string& path) {
            std::string error;
            return OrFail(io::ReadCameraFile(path, &error), error);
          },
          "path"_a, "Reads a ROS camera_info or OpenCV YAML file (ValueError naming it).")
      .def_static(
          "pinhole",
          [](double focal_px, int width_px, int height_px) {
            CameraModel c = MakePinholeCamera(focal_px, width_px, height_px);
            std::string error;
            if (!c.Validate(&error)) Fail(error);
            return c;
          },
          "focal_px"_a, "width_px"_a, "height_px"_a,
          "An ideal pinhole, principal point centred.")
      .def_static(
          "from_matrix", &CameraFromMatrix, "K"_a, "width_px"_a, "height_px"_a,
          "distortion"_a = py::none(), "model"_a = "radtan", "name"_a = "",
          "A camera from its 3 x 3 matrix [[fx, skew, cx], [0, fy, cy], [0, 0, 1]] "
          "(px)\n"
          "and OpenCV's coefficients: radtan (k1 k2 p1 p2 [k3 [k4 k5 k6]]; none:\n"
          "no distortion) or fisheye (k1..k4).")
      .def_static(
          "from_yaml",
          [](const std::string& text) {
            std::string error;
            return OrFail(io::ParseCameraYaml(text, "camera YAML", &error), error);
          },
          "text"_a, "A camera from YAML text (the files' formats).")
      .def(
          "save",
          [](const CameraModel& c, const std::string& path, const std::string& format,
             bool overwrite) {
            if (format != "ros" && format != "opencv")
              Fail("format: '" + format + "' (ros, opencv)");
            SaveText(path,
                     format == "ros" ? io::CameraToRosYaml(c) : io::CameraToOpenCvYaml(c),
                     overwrite);
          },
          "path"_a, "format"_a = "ros", "overwrite"_a = false,
          "Writes the camera file (ROS camera_info or OpenCV FileStorage YAML),\n"
          "atomically; an existing file only with overwrite=True.")
      .def(
          "with_port",
          [](const CameraModel& c, const std::string& path) {
            std::string error;
            return BehindPort(c, OrFail(io::ReadPortFile(path, &error), error), path);
          },
          "path"_a,
          "A copy behind the port of a port file (as `calib-water --port`: a flat or "
          "dome\n"
          "port, its water); project() then maps water points through it.")
      .def(
          "with_port_yaml",
          [](const CameraModel& c, const std::string& text) {
            std::string error;
            return BehindPort(c,
                              OrFail(io::ParsePortYaml(text, "port YAML", &error), error),
                              "port YAML");
          },
          "text"_a, "The same from the port description's YAML text.")
      .def_property_readonly(
          "K",
          [](const CameraModel& c) {
            Eigen::Matrix3d K;
            K << c.fx_px, c.skew_px, c.cx_px, 0.0, c.fy_px, c.cy_px, 0.0, 0.0, 1.0;
            return K;
          },
          "The 3 x 3 camera matrix (px).")
      .def_property_readonly(
          "model",
          [](const CameraModel& c) { return DistortionModelName(c.distortion_model); },
          "'none', 'radtan' or 'fisheye'.")
      .def_readonly("name", &CameraModel::name)
      .def_readonly("width_px", &CameraModel::width_px)
      .def_readonly("height_px", &CameraModel::height_px)
      .def_readonly("fx_px", &CameraModel::fx_px)
      .def_readonly("fy_px", &CameraModel::fy_px)
      .def_readonly("cx_px", &CameraModel::cx_px)
      .def_readonly("cy_px", &CameraModel::cy_px)
      .def_property_readonly(
          "distortion",
          [](const CameraModel& c) {
            return std::vector<double>(c.distortion.begin(),
                                       c.distortion.begin() + c.num_distortion);
          },
          "The model's coefficients (k1, k2, p1, p2, k3, ... for plumb_bob).")
      .def_property_readonly(
          "port",
          [](const CameraModel& c) {
            return std::string(c.flat_port ? "flat" : c.dome_port ? "dome" : "none");
          },
          "'none', 'flat' or 'dome'.")
      .def(
          "project",
          [](const CameraModel& c, const py::object& points_in_cam_mm) {
            const auto points = Rows<3>(points_in_cam_mm, "points_in_cam_mm");
            py::array_t<double> out(
                {static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
            auto o = out.mutable_unchecked<2>();
            for (std::size_t i = 0; i < points.size(); ++i) {
              const auto p = Project(c, points[i]);
              o(i, 0) = p ? p->x() : kNaN;
              o(i, 1) = p ? p->y() : kNaN;
            }
            return out;
          },
          "points_in_cam_mm"_a,
          "(N, 3) camera-frame points (mm; water points through the port, if any) to (N, "
          "2)\n"
          "pixels_px; NaN rows for points the model cannot project (behind, outside its\n"
          "valid region).")
      .def("to_ros_yaml", &io::CameraToRosYaml,
           "The camera as ROS camera_info YAML text.")
      .def("__repr__", [](const CameraModel& c) {
        return "<dockbench.Camera '" + c.name + "' " + std::to_string(c.width_px) + "x" +
               std::to_string(c.height_px) + " fx " + std::to_string(c.fx_px) + ">";
      });

  py::class_<Layout>(m, "Layout",
                     "The station's lights: ids and positions (station frame, mm).")
      .def_static(
          "load",
          [](const std::string& path) {
            std::string error;
            return OrFail(io::ReadLayoutFile(path, &error), error);
          },
          "path"_a, "Reads a layout YAML file (ValueError naming it and the field).")
      .def_static(
          "from_positions",
          [](const py::object& positions_in_station_mm,
             std::optional<std::vector<int>> ids, const std::string& name) {
            const auto rows = Rows<3>(positions_in_station_mm, "positions_in_station_mm");
            Layout l;
            l.name = name;
            if (ids && ids->size() != rows.size())
              Fail("ids: " + std::to_string(ids->size()) + " ids for " +
                   std::to_string(rows.size()) + " positions");
            for (std::size_t i = 0; i < rows.size(); ++i) {
              Landmark k;
              k.id = ids ? (*ids)[i] : static_cast<int>(i);
              k.position_in_station_mm = rows[i];
              l.landmarks.push_back(k);
            }
            std::string error;
            if (!l.Validate(&error)) Fail("layout: " + error);
            return l;
          },
          "positions_in_station_mm"_a, "ids"_a = py::none(), "name"_a = "",
          "A layout from (N, 3) positions (mm); ids default to 0..N-1.")
      .def_readonly("name", &Layout::name)
      .def_property_readonly("ids",
                             [](const Layout& l) {
                               std::vector<int> ids;
                               for (const auto& k : l.landmarks) ids.push_back(k.id);
                               return ids;
                             })
      .def_property_readonly(
          "positions_in_station_mm",
          [](const Layout& l) {
            RowsX3 p(static_cast<Eigen::Index>(l.landmarks.size()), 3);
            for (std::size_t i = 0; i < l.landmarks.size(); ++i)
              p.row(static_cast<Eigen::Index>(i)) = l.landmarks[i].position_in_station_mm;
            return p;
          },
          "(N, 3), layout order.")
      .def_static(
          "from_yaml",
          [](const std::string& text) {
            std::string error;
            return OrFail(io::ParseLayoutYaml(text, "layout YAML", &error), error);
          },
          "text"_a, "A layout from YAML text (the file format).")
      .def("to_yaml", &io::LayoutToYaml, "The layout as YAML text (every digit kept).")
      .def(
          "save",
          [](const Layout& l, const std::string& path, bool overwrite) {
            SaveText(path, io::LayoutToYaml(l), overwrite);
          },
          "path"_a, "overwrite"_a = false,
          "Writes the layout file, atomically; an existing file only with "
          "overwrite=True.")
      .def("__len__", [](const Layout& l) { return l.landmarks.size(); })
      .def("__repr__", [](const Layout& l) {
        return "<dockbench.Layout '" + l.name + "' " +
               std::to_string(l.landmarks.size()) + " lights>";
      });

  py::class_<Candidate>(m, "Candidate", "One pose a solver proposes, with its cost.")
      .def_readonly("R_cam_station", &Candidate::R_cam_station)
      .def_readonly("t_cam_station_mm", &Candidate::t_cam_station_mm)
      .def_readonly("cost", &Candidate::cost,
                    "Half the sum of squared residuals (px^2); NaN for OpenCV's.")
      .def_readonly("rms_px", &Candidate::rms_px)
      .def_readonly("origin", &Candidate::origin);

  py::class_<PoseResult>(m, "PoseResult",
                         "One frame's pose, as `dockbench pose` prints it.")
      .def_readonly("status", &PoseResult::status,
                    "'ok', 'too_few_points', 'inconsistent_fit', ...")
      .def_readonly("ok", &PoseResult::ok)
      .def_readonly("message", &PoseResult::message)
      .def_readonly("solver", &PoseResult::solver)
      .def_readonly("candidates", &PoseResult::candidates, "Best first.")
      .def_property_readonly("R_cam_station",
                             [](const PoseResult& p) -> py::object {
                               if (p.candidates.empty()) return py::none();
                               return py::cast(p.candidates[0].R_cam_station);
                             })
      .def_property_readonly("t_cam_station_mm",
                             [](const PoseResult& p) -> py::object {
                               if (p.candidates.empty()) return py::none();
                               return py::cast(p.candidates[0].t_cam_station_mm);
                             })
      .def_property_readonly(
          "ypr_deg",
          [](const PoseResult& p) -> py::object {
            if (p.candidates.empty()) return py::none();
            const auto e = YawPitchRollFromRotation(p.candidates[0].R_cam_station);
            return py::cast(Eigen::Vector3d(e.yaw_deg, e.pitch_deg, e.roll_deg));
          },
          "Yaw, pitch, roll of the best candidate (deg, the paper's convention).")
      .def_readonly(
          "covariance", &PoseResult::covariance,
          "6 x 6, as the command line orders it: rotation tangent (rad, left increment\n"
          "about camera axes), then t_cam_station (mm); None when not valid.")
      .def_readonly("ypr_sigma_deg", &PoseResult::ypr_sigma_deg)
      .def_readonly("position_sigma_mm", &PoseResult::position_sigma_mm)
      .def_readonly("second_to_best_cost_ratio", &PoseResult::second_to_best_cost_ratio);

  const std::string pose_keywords =
      "\nKeyword options as `dockbench pose --pixels` (None: the default); ValueError\n"
      "on bad input; a solver's failure is a status in the result:\n" +
      KeywordDoc(workflow::PoseOptionTable(), workflow::kLabelledPixels);
  m.def(
      "estimate_pose",
      [](const CameraModel& camera, const Layout& layout, const py::object& pixels_px,
         std::optional<std::vector<int>> ids, const py::kwargs& kwargs) {
        const workflow::PixelPoseOptions o = PixelOptionsOf(kwargs, "estimate_pose");
        const auto pixels = Rows<2>(pixels_px, "pixels_px");
        const std::vector<io::FrameObservation> frames = {
            Frame("0", IdsOf(layout, ids, pixels.size()), pixels)};
        return PoseFrames(camera, layout, frames, o).front();
      },
      "camera"_a, "layout"_a, "pixels_px"_a, "ids"_a = py::none(),
      ("estimate_pose(camera, layout, pixels_px, ids=None, **options): pose from\n"
       "(N, 2) pixels_px of the layout's lights (ids: which, in order; default all,\n"
       "layout order)." +
       pose_keywords)
          .c_str());
  m.def(
      "estimate_poses",
      [](const CameraModel& camera, const Layout& layout, const py::object& pixels_px,
         std::optional<std::vector<int>> ids, const py::kwargs& kwargs) {
        const workflow::PixelPoseOptions o = PixelOptionsOf(kwargs, "estimate_poses");
        return PoseFrames(camera, layout, FramesOf(layout, pixels_px, ids), o);
      },
      "camera"_a, "layout"_a, "pixels_px"_a, "ids"_a = py::none(),
      ("estimate_poses(camera, layout, pixels_px, ids=None, **options): poses of F\n"
       "frames, (F, N, 2) pixels_px, in one call that releases the GIL while it\n"
       "solves. Returns a list of PoseResult." +
       pose_keywords)
          .c_str());

  m.def(
      "pose_options",
      [] {
        return OptionTableList(
            workflow::PoseOptionTable(),
            {{workflow::kLabelledPixels, "pixels"}, {workflow::kCameraFrames, "frames"}});
      },
      "The options of `dockbench pose`, from the one table the command line and\n"
      "these keywords are made of: a list of dicts with flag, keyword, help,\n"
      "default (as the command line prints it) and runs ('pixels': estimate_pose,\n"
      "estimate_poses; 'frames': LightPoser).");
  m.def(
      "calib_options",
      [] {
        return OptionTableList(workflow::CalibOptionTable(),
                               {{workflow::kTargetDetection, "images"},
                                {workflow::kCalibrationSolve, "corners"}});
      },
      "The options of `dockbench calib-air`, as pose_options() lists pose's; runs\n"
      "'images' (calibrate_images takes every option) and 'corners'\n"
      "(calibrate_corners: the solver's and the report's).");

  BindLights(m);
  BindCalibration(m);

  m.def("check_layout", &CheckLayout, "camera"_a, "layout"_a, "envelope_path"_a,
        "trials"_a = py::none(), "seed"_a = py::none(), "threads"_a = 0,
        "`dockbench layout check` of one layout over an envelope file, with its "
        "overrides.\n"
        "Returns a dict: layout, num_lights, planar, symmetry (its explanation),\n"
        "max_usable_range_m (per water type), pass, failures, seed, trials_per_cell and\n"
        "'cells': arrays per cell (distance-major, then bearing, then elevation) of\n"
        "distance_m, bearing_deg, elevation_deg, crlb_rotation_deg, crlb_position_mm,\n"
        "trials, solved, rotation_rms_deg, rotation_p95_deg, position_rms_mm,\n"
        "position_p95_mm, gross_rate (NaN where not defined, as 'n/a' in cells.csv).");
  m.def("compare_layouts", &CompareLayouts, "camera"_a, "layouts"_a, "envelope_path"_a,
        "trials"_a = py::none(), "seed"_a = py::none(), "threads"_a = 0,
        "`dockbench layout compare`: two or more layouts over one envelope and seed.\n"
        "Returns a dict: seed, trials_per_cell, 'layouts' (check_layout's dict of\n"
        "each) and 'by_distance', the report's table as arrays with one row per\n"
        "(layout, distance): layout, distance_m, rotation_rms_deg, crlb_rotation_deg,\n"
        "position_rms_mm, crlb_position_mm, gross_rate, gross_rate_with_prior (means\n"
        "over the cells that solved; NaN where none did), cells, usable_cells,\n"
        "linearised_cells, min_separation_px, max_blob_diameter_px.");
  m.def("run_ground_study_cases", &RunGroundStudyCases, "camera"_a, "layout"_a, "cases"_a,
        py::kw_only(), "noise_levels_px"_a = std::vector<double>{0.0, 3.0, 5.0},
        "trials"_a = 1000, "seed"_a = 1, "solver"_a = "rpnp+refine",
        "opencv_refine_lm"_a = false, "ambiguity_cost_ratio"_a = 2.0, "threads"_a = 0,
        "The ground study of cases in memory: each a dict with id (optional),\n"
        "pixels_px (N, 2) of every light of the layout in layout order, and the truth\n"
        "R_cam_station (3, 3) and t_cam_station_mm (3,). Settings as a study file's\n"
        "(solver: rpnp, rpnp+refine, opencv-iterative|epnp|sqpnp|ippe). Returns what\n"
        "run_ground_study returns.");
  m.def("run_ground_study", &RunGroundStudyFile, "study_path"_a, "trials"_a = py::none(),
        "seed"_a = py::none(), "noise_levels_px"_a = py::none(), "threads"_a = 0,
        "The ground study of a study file (`dockbench groundtest`), with its overrides.\n"
        "Returns a dict: the settings used (seed, solver, trials, noise_levels_px,\n"
        "case_ids), 'levels' (per noise level: failures, the paper's metric, error\n"
        "distributions) and per-trial arrays of shape (levels, cases, trials): ok,\n"
        "ambiguous, position_error_mm, rotation_error_deg (NaN where not ok), and\n"
        "error_ypr_deg_xyz_mm (..., 6). The same seed gives the same arrays.");
}

// Poses from labelled pixels (`estimate_pose`, `estimate_poses`: `dockbench
// pose --pixels`), their result type, and the option tables as lists.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "binding.h"
#include "dockbench/io/json_text.h"
#include "dockbench/io/pose_writer.h"
#include "dockbench/pose/euler.h"
#include "dockbench/workflow/calib_request.h"
#include "dockbench/workflow/pixel_run.h"
#include "dockbench/workflow/pose_filter.h"
#include "dockbench/workflow/pose_request.h"
#include "option_keywords.h"

using namespace pybind11::literals;

namespace dockbench::python {

PoseResult ResultOf(const io::PoseRecord& r) {
  PoseResult p;
  p.status = r.status;
  p.outcome = OutcomeName(r.outcome);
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
  return io::FrameObservation{name, ids, pixels, std::nullopt};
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
workflow::PoseOptions PixelOptionsOf(const py::kwargs& kwargs, const char* function) {
  workflow::PoseOptions options;
  ApplyKeywords(workflow::PoseOptionTable(), workflow::kLabelledPixels, kwargs, function,
                &options);
  std::string error;
  if (!options.Validate(workflow::kLabelledPixels, true, &error)) Fail(error);
  return options;
}

// The frames posed, and with filter=True filtered in order (pixel_run.h), as
// `dockbench pose --pixels [--filter]` does.
std::vector<PoseResult> PoseFrames(const CameraModel& camera, const Layout& layout,
                                   const std::vector<io::FrameObservation>& frames,
                                   const workflow::PoseOptions& options) {
  std::string error;
  auto poser =
      workflow::PixelPoser::Create(camera, layout, options, "pixels", "the layout",
                                   /*by_keyword=*/true, &error);
  if (!poser) Fail(error);
  std::vector<workflow::PixelFrameResult> results;
  {
    py::gil_scoped_release release;  // the C++ loop touches no Python object
    for (const io::FrameObservation& frame : frames) {
      auto result = poser->Process(frame, &error);
      if (!result) break;
      results.push_back(std::move(*result));
    }
  }
  if (results.size() != frames.size()) Fail(error);
  std::vector<PoseResult> out;
  for (const workflow::PixelFrameResult& result : results) {
    out.push_back(ResultOf(result.record));
    if (result.filtered)
      out.back().filter_json = io::JsonText(workflow::FilterJson(*result.filtered));
  }
  return out;
}

}  // namespace

void BindPose(py::module_& m) {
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
      .def_readonly(
          "outcome", &PoseResult::outcome,
          "The status in the vocabulary every dockbench status shares: 'ok',\n"
          "'invalid_options', 'invalid_input', 'non_finite_input', 'degenerate',\n"
          "'no_result' (sound input, no answer: status says why).")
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
      .def_readonly("second_to_best_cost_ratio", &PoseResult::second_to_best_cost_ratio)
      .def_property_readonly(
          "filter",
          [](const PoseResult& p) -> py::object {
            return p.filter_json ? FromJsonText(*p.filter_json) : py::none();
          },
          "With filter=True: the tracker's state after this frame, as `dockbench\n"
          "pose --filter` prints its \"filter\" (docs/tracking.md); None without.");

  const std::string pose_keywords =
      "\nKeyword options as `dockbench pose --pixels` (None: the default); ValueError\n"
      "on bad input; a solver's failure is a status in the result:\n" +
      KeywordDoc(workflow::PoseOptionTable(), workflow::kLabelledPixels);
  m.def(
      "estimate_pose",
      [](const CameraModel& camera, const Layout& layout, const py::object& pixels_px,
         std::optional<std::vector<int>> ids, const py::kwargs& kwargs) {
        const workflow::PoseOptions o = PixelOptionsOf(kwargs, "estimate_pose");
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
         std::optional<std::vector<int>> ids, std::optional<std::vector<double>> times_s,
         const py::kwargs& kwargs) {
        const workflow::PoseOptions o = PixelOptionsOf(kwargs, "estimate_poses");
        std::vector<io::FrameObservation> frames = FramesOf(layout, pixels_px, ids);
        if (times_s) {
          if (times_s->size() != frames.size())
            Fail("times_s: " + std::to_string(times_s->size()) + " times for " +
                 std::to_string(frames.size()) + " frames");
          for (std::size_t f = 0; f < frames.size(); ++f) {
            if (!std::isfinite((*times_s)[f]))
              Fail("times_s: frame " + std::to_string(f) + " is not finite");
            frames[f].time_s = (*times_s)[f];
          }
        }
        return PoseFrames(camera, layout, frames, o);
      },
      "camera"_a, "layout"_a, "pixels_px"_a, "ids"_a = py::none(),
      "times_s"_a = py::none(),
      ("estimate_poses(camera, layout, pixels_px, ids=None, times_s=None, **options):\n"
       "poses of F frames, (F, N, 2) pixels_px, in one call that releases the GIL\n"
       "while it solves; times_s (F,): the frames' times for filter=True (else\n"
       "fps=). Returns a list of PoseResult." +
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
}

}  // namespace dockbench::python

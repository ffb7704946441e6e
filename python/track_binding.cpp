// The tracker from Python (`Tracker`: track/tracker.h, what `dockbench pose
// --filter` runs): feed it a frame's light pixels with their time, read its
// state; with keep_history, the offline smoother's states.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "binding.h"
#include "dockbench/io/json_text.h"
#include "dockbench/track/smoother.h"
#include "dockbench/track/tracker.h"
#include "dockbench/workflow/pose_filter.h"
#include "dockbench/workflow/pose_request.h"
#include "option_keywords.h"

using namespace pybind11::literals;

namespace dockbench::python {
namespace {

// The tracker's keywords of the pose table: the filter's, the layout's sigma
// and the floor on a pixel's sigma.
const std::set<std::string> kTrackerKeywords = {"accel_noise_m_s2",
                                                "angular_accel_noise_deg_s2",
                                                "motion_model",
                                                "manoeuvre_accel_m_s2",
                                                "manoeuvre_angular_accel_deg_s2",
                                                "manoeuvre_time_s",
                                                "max_coast_s",
                                                "layout_sigma_mm",
                                                "attitude_prior",
                                                "centroid_sigma_floor_px"};

class Tracker {
 public:
  Tracker(const CameraModel& camera, const Layout& layout, const py::kwargs& kwargs,
          bool keep_history) {
    for (const auto& [key, value] : kwargs)
      if (!kTrackerKeywords.count(py::str(key)))
        throw py::type_error("Tracker() got an unexpected keyword argument '" +
                             std::string(py::str(key)) + "'");
    workflow::PoseOptions options;
    ApplyKeywords(workflow::PoseOptionTable(),
                  workflow::kLabelledPixels | workflow::kCameraFrames, kwargs, "Tracker",
                  &options);
    std::string error;
    const auto o = workflow::TrackerOptionsOf(options, true, &error);
    if (!o) Fail(error);
    auto t = track::Tracker::Create(camera, layout, *o, &error);
    if (!t) Fail(error);
    tracker_.emplace(std::move(*t));
    tracker_->KeepHistory(keep_history);
  }

  py::object Step(double time_s, const py::object& pixels_px,
                  const std::optional<std::vector<int>>& ids, const py::object& sigma_px,
                  const std::optional<PoseResult>& start) {
    const auto pixels = Rows<2>(pixels_px, "pixels_px");
    if (ids && ids->size() != pixels.size())
      Fail("ids: " + std::to_string(ids->size()) + " ids for " +
           std::to_string(pixels.size()) + " pixels");
    std::vector<double> sigmas(pixels.size(), 0.0);
    if (py::isinstance<py::float_>(sigma_px) || py::isinstance<py::int_>(sigma_px)) {
      sigmas.assign(pixels.size(), sigma_px.cast<double>());
    } else {
      sigmas = sigma_px.cast<std::vector<double>>();
      if (sigmas.size() != pixels.size()) Fail("sigma_px: one per pixel, or one number");
    }
    track::TrackFrame f;
    f.time_s = time_s;
    f.ids_given = ids.has_value();
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      if (!(sigmas[i] > 0.0 && std::isfinite(sigmas[i])))
        Fail("sigma_px: row " + std::to_string(i) + " must be a positive number");
      track::TrackBlob b;
      b.pixel_px = pixels[i];
      b.sigma_px = sigmas[i];
      b.light_id = ids ? (*ids)[i] : -1;
      f.blobs.push_back(b);
    }
    if (start && start->ok && !start->candidates.empty()) {
      Rigid3d pose;
      pose.rotation = start->candidates[0].R_cam_station;
      pose.translation = start->candidates[0].t_cam_station_mm;
      f.start_pose = pose;
      if (start->covariance) f.start_covariance = *start->covariance;
    }
    track::TrackStep step;
    {
      py::gil_scoped_release release;
      step = tracker_->Step(f);
    }
    return FromJsonText(io::JsonText(workflow::FilterJson(step)));
  }

  bool tracking() const { return tracker_->tracking(); }

  py::list Smoothed() const {
    py::list out;
    for (const auto& s : track::Smooth(tracker_->history()))
      out.append(s ? FromJsonText(io::JsonText(workflow::FilterStateJson(*s)))
                   : py::none());
    return out;
  }

 private:
  std::optional<track::Tracker> tracker_;
};

}  // namespace

void BindTrack(py::module_& m) {
  py::class_<Tracker>(
      m, "Tracker",
      "The filter of `dockbench pose --filter` (docs/tracking.md): an iterated\n"
      "error-state Kalman filter over the lights' pixels through an approach.")
      .def(py::init([](const CameraModel& camera, const Layout& layout, bool keep_history,
                       const py::kwargs& kwargs) {
             return std::make_unique<Tracker>(camera, layout, kwargs, keep_history);
           }),
           "camera"_a, "layout"_a, py::kw_only(), "keep_history"_a = false,
           ("Tracker(camera, layout, *, keep_history=False, **options): options as\n"
            "`dockbench pose --filter` takes them: accel_noise_m_s2,\n"
            "angular_accel_noise_deg_s2, motion_model ('constant-velocity', 'singer'),\n"
            "manoeuvre_accel_m_s2, manoeuvre_angular_accel_deg_s2, manoeuvre_time_s,\n"
            "max_coast_s, layout_sigma_mm, attitude_prior. keep_history\n"
            "keeps what smoothed() needs (memory grows with the frames).\n"))
      .def("step", &Tracker::Step, "time_s"_a, "pixels_px"_a, "ids"_a = py::none(),
           "sigma_px"_a = 1.0, "start"_a = py::none(),
           "One frame: (N, 2) pixels_px at time_s (seconds, increasing), ids the\n"
           "lights they are (None: the prediction names them), sigma_px one number or\n"
           "one per pixel; start: a PoseResult of this frame, unambiguous, to start\n"
           "or restart the track from. Returns the frame's dict as `pose --filter`\n"
           "prints it (status, pose, covariance, nis, lights, ...).")
      .def_property_readonly("tracking", &Tracker::tracking)
      .def("smoothed", &Tracker::Smoothed,
           "With keep_history=True: each step's state after the offline smoother\n"
           "(RTS, every frame from all frames of its track), None where it had none.");
}

}  // namespace dockbench::python

// Lights on images from Python: `LightPoser` is workflow::FramePoser, the
// per-frame pipeline of `dockbench pose --image/--images/--video` (detect,
// match, pose, track), on numpy images; `read_image` decodes a file as the
// command line does. The image is wrapped, not copied, and the poser's state
// (tracking, buffers) is guarded, so two threads sharing one poser take
// turns instead of racing.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cstring>
#include <memory>
#include <mutex>
#include <opencv2/imgcodecs.hpp>  // IMREAD_* only: decoding is the codecs plugin's
#include <string>
#include <tuple>
#include <vector>

#include "binding.h"
#include "dockbench/io/image_io.h"
#include "dockbench/io/json_text.h"
#include "dockbench/workflow/pose_frames.h"
#include "dockbench/workflow/pose_request.h"
#include "option_keywords.h"

using namespace pybind11::literals;

namespace dockbench::python {
namespace {

// A numpy image as a cv::Mat over its memory: uint8 or uint16, (H, W),
// (H, W, 1) or (H, W, 3) BGR. `keep` holds the (possibly made contiguous)
// array for as long as the Mat is used.
cv::Mat ImageOf(const py::handle& image, py::array* keep) {
  if (!py::isinstance<py::array>(image)) Fail("image: not a numpy array");
  const auto a = py::reinterpret_borrow<py::array>(image);
  const bool u8 = a.dtype().is(py::dtype::of<std::uint8_t>());
  const bool u16 = a.dtype().is(py::dtype::of<std::uint16_t>());
  if (!u8 && !u16)
    Fail("image: dtype " + std::string(py::str(a.dtype())) + " (give uint8 or uint16)");
  const bool shape_ok =
      a.ndim() == 2 || (a.ndim() == 3 && (a.shape(2) == 1 || a.shape(2) == 3));
  if (!shape_ok) Fail("image: expected shape (H, W), (H, W, 1) or (H, W, 3) (BGR)");
  if (a.shape(0) == 0 || a.shape(1) == 0) Fail("image: empty");
  const std::string size_problem =
      io::ImageSizeProblem(static_cast<int>(std::min<py::ssize_t>(a.shape(1), 1 << 30)),
                           static_cast<int>(std::min<py::ssize_t>(a.shape(0), 1 << 30)));
  if (!size_problem.empty()) Fail("image: " + size_problem);
  *keep = py::array::ensure(a, py::array::c_style);
  if (!*keep) Fail("image: cannot be made contiguous");
  const int channels = a.ndim() == 3 ? static_cast<int>(a.shape(2)) : 1;
  const int type = CV_MAKETYPE(u8 ? CV_8U : CV_16U, channels);
  return cv::Mat(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)), type,
                 keep->mutable_data());
}

// The blobs of a detection as arrays, brightest first (detect.h).
py::dict BlobArrays(const std::vector<lights::Blob>& blobs) {
  const auto n = static_cast<py::ssize_t>(blobs.size());
  py::array_t<double> centroid({n, py::ssize_t{2}}), colour({n, py::ssize_t{3}});
  py::array_t<double> sigma(n), flux(n), peak(n), elongation(n), fill(n);
  py::array_t<int> area(n), fragments(n);
  py::array_t<bool> saturated(n), border_cut(n), found_at_prediction(n);
  auto c = centroid.mutable_unchecked<2>();
  auto col = colour.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const lights::Blob& b = blobs[static_cast<std::size_t>(i)];
    c(i, 0) = b.centroid_px.x();
    c(i, 1) = b.centroid_px.y();
    for (int k = 0; k < 3; ++k) col(i, k) = b.colour_bgr(k);
    sigma.mutable_at(i) = b.centroid_sigma_px;
    flux.mutable_at(i) = b.flux;
    peak.mutable_at(i) = b.peak;
    elongation.mutable_at(i) = b.elongation;
    fill.mutable_at(i) = b.fill;
    area.mutable_at(i) = b.area_px;
    fragments.mutable_at(i) = b.fragments;
    saturated.mutable_at(i) = b.saturated;
    border_cut.mutable_at(i) = b.border_cut;
    found_at_prediction.mutable_at(i) = b.found_at_prediction;
  }
  return py::dict("centroid_px"_a = centroid, "centroid_sigma_px"_a = sigma,
                  "area_px"_a = area, "flux"_a = flux, "peak"_a = peak,
                  "saturated"_a = saturated, "elongation"_a = elongation, "fill"_a = fill,
                  "colour_bgr"_a = colour, "fragments"_a = fragments,
                  "border_cut"_a = border_cut,
                  "found_at_prediction"_a = found_at_prediction);
}

// One frame through the pipeline, as `dockbench pose --images` prints it.
struct LightFrame {
  std::string name;
  workflow::FramePose pose;
  std::vector<int> layout_ids;
};

py::object Pose(const LightFrame& f) {
  return py::cast(ResultOf(workflow::PoseRecordFromFrame(f.pose)));
}

py::dict Detection(const LightFrame& f) {
  const lights::LightDetection& d = f.pose.lights.detection;
  std::vector<lights::Blob> rejected;
  std::vector<std::string> reasons;
  for (const auto& r : d.rejected) {
    rejected.push_back(r.blob);
    reasons.push_back(r.reason);
  }
  py::dict rejected_arrays = BlobArrays(rejected);
  rejected_arrays["reason"] = reasons;
  return py::dict("status"_a = lights::DetectionStatusName(d.status),
                  "message"_a = d.message, "components"_a = d.components,
                  "colour"_a = d.colour, "colour_keyed"_a = d.colour_keyed,
                  "rejected"_a = rejected_arrays);
}

py::array_t<int> BlobOfLight(const LightFrame& f) {
  const auto n = static_cast<py::ssize_t>(f.layout_ids.size());
  py::array_t<int> out(n);
  const auto& blob_of_light = f.pose.lights.match.best.blob_of_light;
  const bool posed = f.pose.has_pose() && blob_of_light.size() == f.layout_ids.size();
  for (py::ssize_t l = 0; l < n; ++l)
    out.mutable_at(l) = posed ? blob_of_light[static_cast<std::size_t>(l)] : -1;
  return out;
}

py::dict Assignment(const LightFrame& f) {
  const lights::MatchResult& m = f.pose.lights.match;
  py::list alternatives;
  for (const auto& alt : m.alternatives)
    alternatives.append(py::dict("R_cam_station"_a = alt.cam_from_station.rotation,
                                 "t_cam_station_mm"_a = alt.cam_from_station.translation,
                                 "score_minus_best"_a = alt.score - m.best.score));
  py::list unmatched;
  for (const auto& u : m.unmatched) unmatched.append(py::make_tuple(u.blob, u.reason));
  const bool posed = f.pose.has_pose();
  return py::dict("method"_a = m.method, "hypotheses"_a = m.hypotheses,
                  "chi2"_a = posed ? m.best.chi2 : kNaN, "dof"_a = posed ? m.best.dof : 0,
                  "cue_cost"_a = posed ? m.best.cue_cost : kNaN,
                  "centroid_sigma_px"_a = m.pixel_sigma_px,
                  "alternatives"_a = alternatives, "unmatched"_a = unmatched);
}

class LightPoser {
 public:
  LightPoser(const CameraModel& camera, const Layout& layout,
             const workflow::PoseOptions& options) {
    std::string error;
    auto poser = workflow::FramePoser::Create(camera, layout, options, &error);
    if (!poser) Fail(error);
    poser_ = std::make_unique<workflow::FramePoser>(std::move(*poser));
    for (const auto& l : layout.landmarks) ids_.push_back(l.id);
  }

  LightFrame Process(const py::handle& image, const std::string& name,
                     std::optional<double> time_s) {
    py::array keep;
    const cv::Mat mat = ImageOf(image, &keep);
    LightFrame f;
    f.name = name;
    f.layout_ids = ids_;
    {
      py::gil_scoped_release release;
      const std::lock_guard<std::mutex> lock(mutex_);
      f.pose = poser_->Process(name, mat, "", nullptr, time_s);
    }
    return f;
  }

  const workflow::FramePoser& poser() const { return *poser_; }

 private:
  std::unique_ptr<workflow::FramePoser> poser_;
  std::vector<int> ids_;
  std::mutex mutex_;
};

py::array ReadImage(const std::string& path) {
  std::string error;
  const cv::Mat m = io::ReadImageFile(path, cv::IMREAD_UNCHANGED, &error);
  if (m.empty()) Fail(error);
  if (m.depth() != CV_8U && m.depth() != CV_16U)
    Fail(path + ": not an 8- or 16-bit image");
  const auto channels = static_cast<py::ssize_t>(m.channels());
  std::vector<py::ssize_t> shape = {m.rows, m.cols};
  if (channels > 1) shape.push_back(channels);
  py::array out = m.depth() == CV_8U ? py::array(py::dtype::of<std::uint8_t>(), shape)
                                     : py::array(py::dtype::of<std::uint16_t>(), shape);
  const std::size_t row_bytes = m.cols * m.elemSize();
  auto* dst = static_cast<std::uint8_t*>(out.mutable_data());
  for (int r = 0; r < m.rows; ++r) std::memcpy(dst + r * row_bytes, m.ptr(r), row_bytes);
  return out;
}

}  // namespace

void BindLights(py::module_& m) {
  py::class_<LightFrame>(m, "LightFrame",
                         "One image through the lights pipeline (`dockbench pose "
                         "--images`): detection,\n"
                         "assignment of blobs to lights, pose.")
      .def_readonly("name", &LightFrame::name)
      .def_property_readonly(
          "status",
          [](const LightFrame& f) {
            return std::string(lights::FrameStatusName(f.pose.lights.status));
          },
          "'ok', 'ambiguous', 'partial_observation', "
          "'no_consistent_assignment', 'no_lights', 'invalid_image', ...")
      .def_property_readonly("message",
                             [](const LightFrame& f) { return f.pose.lights.message; })
      .def_property_readonly(
          "ok", [](const LightFrame& f) { return f.pose.ok(); },
          "One assignment explains the image.")
      .def_property_readonly(
          "has_pose", [](const LightFrame& f) { return f.pose.has_pose(); },
          "A pose is given (ok, or ambiguous: see "
          "assignment['alternatives']).")
      .def_property_readonly("pose", &Pose,
                             "PoseResult of the matched lights (as estimate_pose's).")
      .def_property_readonly(
          "blobs",
          [](const LightFrame& f) { return BlobArrays(f.pose.lights.detection.blobs); },
          "Dict of arrays, brightest first (the second look's finds after the\n"
          "detection's): centroid_px (B, 2), centroid_sigma_px, area_px, flux, peak,\n"
          "saturated, elongation, fill, colour_bgr (B, 3), fragments, border_cut,\n"
          "found_at_prediction.")
      .def_property_readonly("detection", &Detection,
                             "Dict: status, message, components (before rejection), "
                             "colour, colour_keyed,\n"
                             "rejected (the rejected blobs' arrays and a 'reason' list).")
      .def_property_readonly("blob_of_light", &BlobOfLight,
                             "(N,) index into blobs of each light, layout order; -1 "
                             "unmatched or no pose.")
      .def_property_readonly("matched_ids",
                             [](const LightFrame& f) { return f.pose.matched_ids; })
      .def_property_readonly("assignment", &Assignment,
                             "Dict: method, hypotheses, chi2, dof, cue_cost, "
                             "centroid_sigma_px,\n"
                             "alternatives (R_cam_station, t_cam_station_mm, "
                             "score_minus_best), unmatched [(blob, reason)].")
      .def_property_readonly(
          "tracking",
          [](const LightFrame& f) {
            return std::string(lights::TrackingStateName(f.pose.lights.tracking));
          })
      .def_property_readonly(
          "navigation",
          [](const LightFrame& f) -> py::object {
            if (!f.pose.navigation) return py::none();
            const navigation::NavigationFix& n = *f.pose.navigation;
            return py::dict("latitude_deg"_a = n.latitude_deg,
                            "longitude_deg"_a = n.longitude_deg, "depth_m"_a = n.depth_m,
                            "ned_from_station_m"_a = n.ned_from_station_m);
          },
          "With survey=: the camera's fix (latitude_deg, longitude_deg, depth_m,\n"
          "ned_from_station_m) as `dockbench pose --survey` prints it; None without.")
      .def_property_readonly(
          "filter",
          [](const LightFrame& f) -> py::object {
            if (!f.pose.filter) return py::none();
            return FromJsonText(io::JsonText(workflow::FilterJson(*f.pose.filter)));
          },
          "With filter=True: the tracker's state after this frame, as `dockbench\n"
          "pose --filter` prints its \"filter\" (docs/tracking.md); None without.")
      .def_property_readonly("detect_ms",
                             [](const LightFrame& f) { return f.pose.lights.detect_ms; })
      .def_property_readonly("match_ms",
                             [](const LightFrame& f) { return f.pose.lights.match_ms; })
      .def("__repr__", [](const LightFrame& f) {
        return "<dockbench.LightFrame '" + f.name + "' " +
               lights::FrameStatusName(f.pose.lights.status) + ", " +
               std::to_string(f.pose.lights.detection.blobs.size()) + " blobs>";
      });

  py::class_<LightPoser>(m, "LightPoser",
                         "The lights pipeline of `dockbench pose --images` on numpy "
                         "images: one per\n"
                         "sequence (it keeps the track and its buffers).")
      .def(py::init([](const CameraModel& camera, const Layout& layout,
                       const py::kwargs& kwargs) {
             workflow::PoseOptions options;
             ApplyKeywords(workflow::PoseOptionTable(), workflow::kCameraFrames, kwargs,
                           "LightPoser", &options);
             std::string error;
             if (!options.Validate(workflow::kCameraFrames, true, &error)) Fail(error);
             return std::make_unique<LightPoser>(camera, layout, options);
           }),
           "camera"_a, "layout"_a,
           ("LightPoser(camera, layout, **options): the options of `dockbench pose\n"
            "--images`, as keywords (None: the default). ValueError naming the option\n"
            "when one is bad:\n" +
            KeywordDoc(workflow::PoseOptionTable(), workflow::kCameraFrames))
               .c_str())
      .def("process", &LightPoser::Process, "image"_a, "name"_a = "",
           "time_s"_a = py::none(),
           "One image: (H, W) or (H, W, 3) BGR, uint8 or uint16, the camera's size\n"
           "(a wrong size is status 'invalid_image'). Returns a LightFrame; releases\n"
           "the GIL while it runs. time_s: the frame's time for filter=True (else its\n"
           "number / fps).")
      .def_property_readonly(
          "layout", [](const LightPoser& p) { return p.poser().layout(); },
          "The layout it matches against (blob_of_light is in its order).")
      .def_property_readonly(
          "pipeline_camera",
          [](const LightPoser& p) { return p.poser().pipeline_camera(); },
          "The camera the pipeline poses with (a field's with field even or odd).");

  m.def("read_image", &ReadImage, "path"_a,
        "An image file decoded as the command line does (unchanged depth and\n"
        "channels; BGR): a uint8 or uint16 array. ValueError naming the file.");
}

}  // namespace dockbench::python

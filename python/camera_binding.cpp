// `dockbench.Camera`: a camera file's model, made, loaded, saved and
// projected through from Python.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "binding.h"
#include "dockbench/io/camera_io.h"
#include "dockbench/pose/camera.h"

using namespace pybind11::literals;

namespace dockbench::python {
namespace {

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

}  // namespace

void BindCamera(py::module_& m) {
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
}

}  // namespace dockbench::python

// What the module's binding files share: the failure that becomes a Python
// ValueError, the checked conversion of numpy arrays, and the pose result
// every pose-returning call gives. Internal to the module.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "dockbench/io/file_util.h"
#include "dockbench/io/pose_writer.h"

namespace dockbench::python {

namespace py = pybind11;

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] inline void Fail(const std::string& message) {
  throw py::value_error(message);
}

// An array's numbers are real: float, int or unsigned (a complex array would
// lose its imaginary part to the cast without a word).
// Anything numpy can convert is taken (a list, a tuple, an array); a string
// or None is the wrong type, not a bad array.
inline void RequireReal(const py::handle& value, const std::string& name) {
  if (value.is_none() || py::isinstance<py::str>(value) ||
      py::isinstance<py::bytes>(value))
    throw py::type_error(
        name + ": expected an array of numbers, got " +
        std::string(py::str(py::type::handle_of(value).attr("__name__"))));
  if (!py::isinstance<py::array>(value)) return;
  const char kind = py::reinterpret_borrow<py::array>(value).dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    Fail(name + ": not an array of real numbers (dtype kind '" + std::string(1, kind) +
         "')");
}

// An (N, k) float array as rows, refusing other shapes and non-finite values
// with the argument's name.
template <int K>
std::vector<Eigen::Matrix<double, K, 1>> Rows(const py::handle& array,
                                              const std::string& name,
                                              bool allow_nan = false) {
  RequireReal(array, name);
  const auto a =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!a) Fail(name + ": not a numeric array");
  if (a.ndim() != 2 || a.shape(1) != K)
    Fail(name + ": expected shape (N, " + std::to_string(K) + ")");
  std::vector<Eigen::Matrix<double, K, 1>> rows(static_cast<std::size_t>(a.shape(0)));
  const auto r = a.template unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    for (int k = 0; k < K; ++k) {
      const double v = r(i, k);
      if (!allow_nan && !std::isfinite(v))
        Fail(name + ": row " + std::to_string(i) + " is not finite");
      rows[static_cast<std::size_t>(i)](k) = v;
    }
  return rows;
}

// A vector of K finite values (any array-like of that size).
template <int K>
Eigen::Matrix<double, K, 1> Vector(const py::handle& value, const std::string& name) {
  RequireReal(value, name);
  const auto a =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a || a.size() != K) Fail(name + ": expected " + std::to_string(K) + " numbers");
  Eigen::Matrix<double, K, 1> v;
  for (int k = 0; k < K; ++k) {
    v(k) = a.data()[k];
    if (!std::isfinite(v(k))) Fail(name + ": not finite");
  }
  return v;
}

// The value a dockbench reader returns, or its message as a ValueError:
// `std::string error; return OrFail(io::ReadCameraFile(path, &error), error);`
template <typename T>
T OrFail(std::optional<T> value, const std::string& error) {
  if (!value) Fail(error);
  return std::move(*value);
}

// One array of a field per row (cells, table rows): what the module returns
// for each column of a table.
template <typename Row, typename Get>
py::array_t<double> Column(const std::vector<Row>& rows, Get get) {
  py::array_t<double> a(static_cast<py::ssize_t>(rows.size()));
  auto m = a.template mutable_unchecked<1>();
  for (std::size_t i = 0; i < rows.size(); ++i)
    m(static_cast<py::ssize_t>(i)) = static_cast<double>(get(rows[i]));
  return a;
}

// Rows back to an (N, k) float array.
template <int K>
py::array_t<double> ArrayOfRows(const std::vector<Eigen::Matrix<double, K, 1>>& rows) {
  py::array_t<double> out({static_cast<py::ssize_t>(rows.size()), py::ssize_t{K}});
  auto o = out.template mutable_unchecked<2>();
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int k = 0; k < K; ++k) o(static_cast<py::ssize_t>(i), k) = rows[i](k);
  return out;
}

struct Candidate {
  Eigen::Matrix3d R_cam_station;
  Eigen::Vector3d t_cam_station_mm;
  double cost = 0.0, rms_px = 0.0;
  std::string origin;
};

// One frame's pose: what `dockbench pose` prints, as arrays.
struct PoseResult {
  std::string status, message, solver;
  std::string outcome;  // OutcomeName of the shared vocabulary
  bool ok = false;
  std::vector<Candidate> candidates;
  std::optional<Eigen::Matrix<double, 6, 6>>
      covariance;  // rotation (rad), translation (mm)
  std::optional<Eigen::Vector3d> ypr_sigma_deg, position_sigma_mm;
  double second_to_best_cost_ratio = kNaN;
  std::optional<std::string> filter_json;  // with filter=True: pose_filter.h's JSON
};

PoseResult ResultOf(const io::PoseRecord& record);
// A JSON text as Python objects (json.loads).
inline py::object FromJsonText(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

// Writes text the module produced to a file, atomically, under the command
// line's rules (io/output_set.h): an existing file is replaced when
// dockbench wrote it or with overwrite=True.
inline void SaveText(const std::string& path, const std::string& text, bool overwrite) {
  std::string error;
  if (!io::WriteFileAtomically(path, text, &error, overwrite, "overwrite=True"))
    Fail(error);
}

// The bindings of each part (one file each), called by the module's
// definition in this order: a part may use the types of those before it.
void BindCamera(py::module_& m);
void BindLayout(py::module_& m);
void BindPose(py::module_& m);
void BindLights(py::module_& m);
void BindTrack(py::module_& m);
void BindCalibration(py::module_& m);
void BindStudies(py::module_& m);
void BindDesign(py::module_& m);

}  // namespace dockbench::python

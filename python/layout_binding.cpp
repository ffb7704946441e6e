// `dockbench.Layout`: a station's lights, made, loaded and saved from
// Python.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "binding.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/symmetry.h"

using namespace pybind11::literals;

namespace dockbench::python {
namespace {

using RowsX3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

}  // namespace

void BindLayout(py::module_& m) {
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
}

}  // namespace dockbench::python

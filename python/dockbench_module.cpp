// The `dockbench` Python module: the libraries' own functions on numpy
// arrays, no shelling out. Frames and units are in the names as in C++
// (R_cam_station, t_cam_station_mm, pixels_px). Every failure the C++ side
// reports as a status or message is a ValueError carrying the same one-line
// message; no input reaches a C++ function unchecked (shapes, finiteness,
// ids), so no call can crash the interpreter.
#include <pybind11/pybind11.h>

#include "binding.h"

PYBIND11_MODULE(dockbench, m) {
  using namespace dockbench::python;
  m.doc() =
      "dockbench: pose of a docking station from its lights, calibration and studies.\n"
      "Frames and units are in the names: R_cam_station and t_cam_station_mm map "
      "station\n"
      "points (mm) into the camera frame (x right, y down, z forward); pixels_px are\n"
      "(u, v) with the origin at the top-left pixel's centre.";

  // One binding file per part, as pycolmap's bind_* files.
  BindCamera(m);
  BindLayout(m);
  BindPose(m);
  BindLights(m);
  BindTrack(m);
  BindCalibration(m);
  BindStudies(m);
  BindDesign(m);
}

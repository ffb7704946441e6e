// Landmark layouts: the lights of a docking station in the station frame.
//
// Station frame: origin at the centre of the landmark circle, x and y in the
// ring plane, z along the cone axis (pointing into the dock, away from an
// approaching camera). Millimetres.

// Files: dockbench/io/layout_io.h.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace dockbench {

struct Landmark {
  int id = 0;
  Eigen::Vector3d position_in_station_mm = Eigen::Vector3d::Zero();
  std::string colour;  // empty when not given
  std::string group;   // empty when not given
  // LED emission half-angle about the station's -z axis (towards an
  // approaching vehicle), degrees; 0 when not given (a checker's default applies).
  double emission_half_angle_deg = 0.0;
  // Diameter of the emitting area (LED dome or diffuser), mm; 0 when not
  // given. A light larger than the others distinguishes it in an image.
  double diameter_mm = 0.0;
};

// The angle (deg) between a light's emission axis, station -z (towards an
// approaching vehicle), and the direction from the light to the camera: 0
// head-on, 90 and more from the unlit side. Compared with
// emission_half_angle_deg to say whether the camera is in the light's cone.
double OffEmissionAxisDeg(const Landmark& light,
                          const Eigen::Vector3d& camera_in_station_mm);

// The most lights a layout may have: a docking station has tens; a larger
// file is a mistake (or an attack on the tools' time), refused at once.
constexpr std::size_t kMaxLandmarks = 1000;

struct Layout {
  std::string name;
  std::vector<Landmark> landmarks;

  // Index of the landmark with this id, or -1.
  int IndexOf(int id) const;
  std::vector<Eigen::Vector3d> Positions() const;
  // Ids unique, positions finite, 4 to kMaxLandmarks landmarks, no two
  // closer than min_separation_mm, not all on one line.
  bool Validate(std::string* error, double min_separation_mm = 1e-6) const;
};

// A layout too small to be a docking station in millimetres (its lights
// within 20 mm of one another: a layout written in metres, radius 0.6):
// the warning to give, naming the span; "" otherwise.
std::string LayoutUnitWarning(const Layout& layout);

// n lights uniformly on a circle of radius_mm in the station z = 0 plane,
// light k at angle start_angle_deg + k * 360/n (measured from station +x
// towards +y), ids 0..n-1.
Layout MakeRingLayout(int n, double radius_mm, double start_angle_deg = 0.0);
// The paper's station: 8 lights on a 600 mm radius.
Layout MakePaperStationLayout();

// Plane fitted through the landmarks: planar when every landmark is within
// tolerance_mm of it. Normal is unit length; centroid in the station frame.
struct LayoutPlane {
  bool planar = false;
  Eigen::Vector3d centroid_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double max_distance_mm = 0.0;
};
LayoutPlane FitLayoutPlane(const std::vector<Eigen::Vector3d>& points_mm,
                           double tolerance_mm = 1e-6);

}  // namespace dockbench

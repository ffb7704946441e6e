// `dockbench layout check`: what a landmark layout will give over an approach
// envelope, before the station is built. Per cell of the envelope grid
// (distance x bearing x elevation): the Cramer-Rao bound of rotation and
// position, a Monte-Carlo run of the actual solver (RPnP + refinement, with
// pointing jitter and pixel noise), the gross-error rate of the planar
// ambiguity with and without an attitude prior, and detectability; for the
// layout: its symmetries, the maximum usable range per water type, and a
// verdict against the requirements.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "dockbench/layout/detectability.h"
#include "dockbench/layout/envelope.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/rigid3.h"
#include "dockbench/pose/symmetry.h"

namespace dockbench::layout {

// The camera's pose for a cell: at distance_m from the station origin, in the
// direction given by bearing (about the station's y axis, positive towards
// station +x) and elevation (positive above the axis, i.e. towards station
// -y), on the side the lights face (station -z), looking at the origin with
// its y axis as close to station +y (down) as the aim allows.
Rigid3d CellCamFromStation(double distance_m, double bearing_deg, double elevation_deg);

struct CellResult {
  double distance_m = 0, bearing_deg = 0, elevation_deg = 0;
  Rigid3d cam_from_station;      // nominal, no jitter
  double crlb_rotation_deg = 0;  // RMS bound (sqrt trace), at the nominal pose
  double crlb_position_mm = 0;
  bool crlb_valid = false;
  bool crlb_unobservable =
      false;  // full rank but barely: the pose is not determined (PoseCovariance)
  Detectability detectability;  // at the nominal pose, first water type
  int trials = 0, solved = 0;   // solved: all lights in the image and a pose returned
  double rotation_rms_deg = 0, rotation_p95_deg = 0, position_rms_mm = 0,
         position_p95_mm = 0;
  double gross_rate = 0;              // rotation error > 10 deg
  double gross_rate_with_prior = -1;  // -1 when the envelope has no prior
  // The Monte-Carlo RMS within 20 % of the bound (gross trials excluded):
  // where false, the linearisation behind the bound does not hold.
  bool linearisation_holds = false;
  // Per requirement: the requirement's quantile of the errors (deg, mm).
  std::vector<double> rotation_quantile_deg, position_quantile_mm;
};

struct LayoutCheckResult {
  std::string layout_name;
  int num_lights = 0;
  bool planar = false;
  SymmetryReport symmetry;
  std::vector<double> max_usable_range_m;  // per water type
  std::vector<CellResult> cells;           // distance-major, then bearing, then elevation
  bool pass = true;
  std::vector<std::string> failures;  // one line per failing (cell, requirement)
};

struct LayoutCheckOptions {
  int threads = 0;  // 0: all cores
  std::function<void(int done, int total)> progress;
};

LayoutCheckResult RunLayoutCheck(const Layout& layout, const CameraModel& camera,
                                 const Envelope& envelope,
                                 const LayoutCheckOptions& options = {});

}  // namespace dockbench::layout

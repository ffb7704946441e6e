// A ground-experiment study file: the paper's noise study on one's own
// station (docs/groundtest.md has the full format).
//
//   camera: cameras/cam.yaml          # relative to this file
//   layout: layouts/station.yaml
//   noise_levels_px: [0, 3, 5]
//   trials: 1000
//   seed: 2018
//   solver: rpnp+refine               # rpnp, rpnp+refine, opencv-ippe, ...
//   cases:
//     - id: a
//       image: images/a.png           # optional, for the record
//       pixels: {0: [u, v], 1: [u, v], ...}
//       ground_truth:                  # either direct values ...
//         yaw_pitch_roll_deg: [0.0, 4.5, -0.8]
//         position_mm: [99.2, -73.6, 3686.5]
//       # ... or instrument readings (instruments.h):
//       # ground_truth:
//       #   compass: {convention: ned-zyx, mounting: optical,
//       #             camera: {heading_deg: .., pitch_deg: .., roll_deg: ..},
//       #             station: {heading_deg: .., pitch_deg: .., roll_deg: ..}}
//       #   geodetic: {camera: {latitude_deg: .., longitude_deg: .., height_m: ..},
//       #              station: {...}}
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dockbench/pose/camera.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/rigid3.h"

namespace dockbench::groundtest {

struct GroundCase {
  std::string id;
  std::string image;              // optional
  std::vector<int> landmark_ids;  // in layout order
  std::vector<Eigen::Vector2d> pixels_px;
  Rigid3d truth_cam_from_station;
  std::string orientation_source;  // "yaw_pitch_roll" or "compass"
  std::string position_source;     // "position_mm" or "geodetic"
};

// The solver each trial runs: RPnP alone, RPnP and the refinement
// (dockbench's), or one of OpenCV's solvePnP methods (the peer).
enum class StudySolver {
  kRpnp,
  kRpnpRefine,
  kOpenCvIterative,
  kOpenCvEpnp,
  kOpenCvSqpnp,
  kOpenCvIppe,
};
// "rpnp", "rpnp+refine", "opencv-iterative", ... as the study file says.
const char* StudySolverName(StudySolver solver);
// nullopt for a name that is none of those.
std::optional<StudySolver> ParseStudySolver(const std::string& name);
// "unknown solver 'x' (rpnp, rpnp+refine, ...)".
std::string UnknownStudySolver(const std::string& name);

struct StudySettings {
  std::vector<double> noise_levels_px = {0.0, 3.0, 5.0};
  int trials = 1000;
  std::uint64_t seed = 1;
  // With opencv_refine_lm, solvePnPRefineLM after an OpenCV solver.
  StudySolver solver = StudySolver::kRpnpRefine;
  bool opencv_refine_lm = false;
  // A trial is ambiguous when the second-best candidate's cost is within this
  // factor of the best's.
  double ambiguity_cost_ratio = 2.0;
};

struct Study {
  std::string path;
  std::string camera_path, layout_path;  // as resolved
  CameraModel camera;
  Layout layout;
  StudySettings settings;
  std::vector<GroundCase> cases;
};

// The largest study run: cases x noise levels x trials, so that a run ends
// within hours and its trials.csv stays within a few GB (docs/groundtest.md).
constexpr long long kMaxGroundTrials = 20000000;
// False and *error naming the fields when a study (its file, or a --trials
// override) is larger than that.
bool CheckStudySize(const Study& study, std::string* error);

// The rules a study file's parser applies, for a study built in memory (the
// Python module's cases): settings in range, at least one case, unique ids,
// every light labelled once in layout order with a finite pixel inside the
// image, a rotation for the truth and the station 1 mm to 100 km in front of
// the camera. False with *error naming the case and field.
bool CheckStudy(const Study& study, std::string* error);

std::optional<Study> ReadStudyFile(const std::string& path, std::string* error);
// Same from text; camera and layout paths resolve against base_dir.
std::optional<Study> ParseStudyYaml(const std::string& text, const std::string& source,
                                    const std::string& base_dir, std::string* error);

// Cases whose ground truth puts the station within 100 mm of the camera (a
// position written in metres: a 3.69 "mm" range): one warning each, naming
// the case and the distance; empty when none.
std::vector<std::string> StudyUnitWarnings(const Study& study);

}  // namespace dockbench::groundtest

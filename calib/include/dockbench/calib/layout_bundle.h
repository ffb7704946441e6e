// Fitting a station's layout from identified lights in many frames: a
// bundle adjustment, each frame's pose and every light's position free,
// beside the calibration's (calibrate.h). workflow/layout_fit.h gets the
// frames from footage.
//
// A drawing is not the station that was built. Given frames whose lights
// have been identified (the matcher, with a cue for a symmetric ring), the
// fit minimises the robust (Huber) reprojection error over all frames. Images
// fix the layout only up to a similarity: the gauge is pinned by three
// conditions on the fitted positions p_i against the starting ones q_i,
//   centroid:    sum_i (p_i - q_i) = 0,
//   orientation: sum_i (p_i - c) x (q_i - c_q) = 0 (the Procrustes rotation
//                from q to p is the identity),
//   scale:       the RMS distance from the centroid equals the starting
//                layout's (scale_by_rms_radius), or one stated distance
//                between two lights (scale_distance_mm),
// each a residual of heavy weight, so the covariance of the positions is the
// one of shape in that gauge. The result says how far each light moved and
// with what uncertainty, so a user can tell a wrong drawing from noise.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "dockbench/pose/camera.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/outcome.h"
#include "dockbench/pose/rigid3.h"

namespace dockbench::calib {

struct LayoutFitFrame {
  std::string name;               // for reports (e.g. the image file)
  Rigid3d cam_from_station;       // starting pose (the matcher's)
  std::vector<int> landmark_ids;  // identified lights
  std::vector<Eigen::Vector2d> pixels_px;
  std::vector<double> sigmas_px;  // centroid sigma per light; <= 0: 1 px
};

constexpr double kMinScaleDistanceMm = 1.0;
constexpr double kMaxScaleDistanceMm = 1e5;

struct LayoutFitOptions {
  // Huber scale in units of each light's sigma (pixels / sigma).
  double huber_sigmas = 3.0;
  // Floor on each light's sigma (px). A bloomed LED's centroid is not better
  // than about half a pixel whatever its noise-limited sigma says (halo
  // asymmetry, interlacing, JPEG); without a floor the Huber loss treats
  // every residual as an outlier and the solve crawls.
  double sigma_floor_px = 0.5;
  // Scale: the starting layout's RMS radius about its centroid (default), or
  // when scale_distance_mm > 0 the distance between the two lights
  // scale_ids (a tape measurement on the built station).
  // 0, or in [kMinScaleDistanceMm, kMaxScaleDistanceMm]: a tape
  // measurement between a station's lights, not a unit mistake.
  double scale_distance_mm = 0.0;
  int scale_ids[2] = {0, 0};
  // Keep the lights in one plane (z = 0 of the station frame): a ring of
  // lights on a rim. Off: z free per light.
  bool planar = false;
  // A frame of 4 lights has 8 residuals for its own 6 pose parameters: it
  // says little about the layout, and a wrong identity in it hides in the
  // 2 left over, out of reach of the frame rejection below.
  int min_lights_per_frame = 5;
  int max_iterations = 200;
  // Free the camera's fx, fy, cx, cy, k1 and k2 as well (self-calibration
  // on the footage): a diagnostic for residuals that the layout cannot
  // absorb, e.g. a distortion calibrated on views that do not reach the
  // image corners. Radial-tangential or no distortion, no port, no skew.
  bool free_intrinsics = false;
  // After each solve, frames whose RMS exceeds this many times the median
  // frame's (and min_frame_rms_limit_px) are dropped and the fit re-solved:
  // an identity that passed a widened gate wrongly, or a frame combed by
  // motion, would otherwise bend every light. 0: keep every frame.
  double max_frame_rms_factor = 3.0;
  double min_frame_rms_limit_px = 2.0;
  bool Validate(std::string* error) const;
};

enum class LayoutFitStatus {
  kOk,
  kInvalidInput,   // options, layout, frames (unknown ids, non-finite values)
  kTooFewFrames,   // fewer than 2 usable frames, or a light seen in fewer than 2
  kNoConvergence,  // the solver failed or stopped without converging
  kSingular,       // the covariance is rank-deficient (e.g. frames all from one view)
};
const char* LayoutFitStatusName(LayoutFitStatus status);
// Its shared outcome (pose/outcome.h).
Outcome OutcomeOf(LayoutFitStatus status);

struct LightFit {
  int id = 0;
  Eigen::Vector3d start_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d fitted_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_mm =
      Eigen::Vector3d::Zero();  // 1-sigma per axis, in the gauge above
  int observations = 0;
  double rms_px = 0.0;  // this light's reprojection RMS after the fit
};

struct LayoutFitResult {
  LayoutFitStatus status = LayoutFitStatus::kInvalidInput;
  std::string message;
  bool ok() const { return status == LayoutFitStatus::kOk; }
  Layout layout;                 // the fitted layout (ids and attributes of the start)
  std::vector<LightFit> lights;  // in the layout's order
  std::vector<Rigid3d> cam_from_station;  // per usable frame, after the fit
  std::vector<std::string> frames_used;
  std::vector<std::pair<std::string, double>>
      frames_rejected;  // name, RMS (px) when dropped
  int observations = 0;
  double rms_start_px =
      0.0;  // each frame posed on the starting layout (poses refined alone)
  double rms_fitted_px = 0.0;
  int iterations = 0;
  // The camera after the fit (the given one unless free_intrinsics), and the
  // 1-sigma of fx, fy, cx, cy, k1, k2 (zero when held).
  CameraModel camera;
  bool intrinsics_free = false;
  std::array<double, 6> intrinsic_sigmas{};
};

LayoutFitResult FitLayout(const CameraModel& camera, const Layout& start,
                          const std::vector<LayoutFitFrame>& frames,
                          const LayoutFitOptions& options);

// The fitted layout as a layout file, with a comment header saying where it came from.
std::string FittedLayoutYaml(const LayoutFitResult& fit, const std::string& layout_path);

}  // namespace dockbench::calib

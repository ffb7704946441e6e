// Robustness of the image pipeline (lights/) to the paper's image
// deformations, measured on rendered frames with known truth: per
// deformation and level, the share of frames with a correct pose and the
// median position error. `dockbench robustness` prints it; docs/ keeps the
// generated table. A study like the ground study, so it lives with it: it
// renders (render/) and runs the pipeline (lights/), which link neither
// each other nor this.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dockbench/lights/frame.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/layout.h"
#include "dockbench/render/render.h"

namespace dockbench::groundtest {

// A straight approach along the station axis from from_mm to to_mm (range
// of the station origin), n frames, with a slow lateral weave and small
// yaw/pitch/roll, as a vehicle homing on the station sees it.
std::vector<Rigid3d> ApproachPoses(double from_mm, double to_mm, int n);

// A frame is correct when it has a pose whose status is not "ambiguous" (a
// symmetric relabeling the matcher could not decide is a guess), every
// matched light is assigned the blob nearest to its true projection (within
// 3 px), the position error is below max_position_error_fraction of the
// range and the rotation error below max_rotation_error_deg.
struct FrameScore {
  bool has_pose = false;
  bool assignment_correct = false;
  bool correct = false;
  double position_error_mm = 0.0;
  double rotation_error_deg = 0.0;
};
FrameScore ScoreFrame(const render::RenderedFrame& truth,
                      const Rigid3d& true_cam_from_station,
                      const lights::FrameResult& result,
                      double max_position_error_fraction = 0.05,
                      double max_rotation_error_deg = 2.0);

struct RobustnessOptions {
  int trials = 40;  // frames per level
  std::vector<double> ranges_mm = {3000.0, 8000.0,
                                   15000.0};  // trials cycle through these
  std::uint64_t seed = 1;
  // The base: the "none" row renders it as given; every other row sets its
  // own deformation (blur, hsv, gamma or illumination) to the row's level in
  // place of the base's value of that one and keeps the base's others.
  render::RenderOptions render;
  lights::FramePipelineOptions pipeline;
};

struct RobustnessRow {
  std::string deformation;  // "none", "blur", "hsv", "gamma", "illumination"
  double level = 0.0;
  int frames = 0;
  int with_pose = 0;
  int correct = 0;
  double median_position_error_mm = 0.0;  // over frames with a pose; NaN without any
};

// The paper's levels: blur sigma 1-10 px, HSV scale 0.5-1, gamma 0.2-3.5,
// plus a non-uniform illumination strength 0.2-0.8.
std::vector<RobustnessRow> RunRobustnessStudy(const CameraModel& camera,
                                              const Layout& layout,
                                              const RobustnessOptions& options,
                                              std::string* error);

std::string RobustnessMarkdown(const std::vector<RobustnessRow>& rows,
                               const RobustnessOptions& options,
                               const std::string& camera_name,
                               const std::string& layout_name);

}  // namespace dockbench::groundtest

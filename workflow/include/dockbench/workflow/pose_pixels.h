// Pose on labelled pixels, frame by frame (what `dockbench pose --pixels`
// runs): each frame's landmark ids looked up in the layout, then posed by
// dockbench's solver (RPnP + refinement) or, for comparison, one of
// OpenCV's (peer/), into the records the writers print (io/pose_writer.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dockbench/io/observations_io.h"
#include "dockbench/io/pose_writer.h"
#include "dockbench/peer/opencv_pnp.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/estimate.h"
#include "dockbench/pose/layout.h"
#include "dockbench/workflow/pose_request.h"

namespace dockbench::workflow {

// The solvers' settings of a run.
struct PixelPoseOptions {
  // dockbench's solver (ignored with an OpenCV one).
  PoseEstimatorOptions estimator;
  std::optional<peer::OpenCvPnpMethod> opencv_method;  // nullopt: dockbench's
  bool opencv_refine_lm = false;  // cv::solvePnPRefineLM after an OpenCV solver
  // Two landmark ids that RPnP takes as its axis, in every frame; empty:
  // RPnP's own choice.
  std::vector<int> axis_pair_ids;
};

// The request's options (pose_request.h) as the solvers take them.
PixelPoseOptions PixelPoseOptionsOf(const PoseOptions& options);

// false and *error (naming the option: "options: ...", "--axis-pair: ...")
// when the options cannot act.
bool CheckPixelPoseOptions(const PixelPoseOptions& options, std::string* error);

// One frame's record (the options checked first by CheckPixelPoseOptions);
// nullopt and *error as PosePixelFrames says. What a run that streams its
// frames calls per frame.
std::optional<io::PoseRecord> PosePixelFrame(
    const CameraModel& camera, const Layout& layout, const io::FrameObservation& frame,
    const PixelPoseOptions& options, const std::string& source,
    const std::string& layout_name, std::string* error);

// One record per frame, in order. nullopt and *error when a frame names a
// landmark id the layout does not have ("<source>: frame 'f': landmark id 9
// is not in layout <layout_name>") or lacks an axis-pair id; the options
// are checked first (CheckPixelPoseOptions). source and layout_name only
// label the messages.
std::optional<std::vector<io::PoseRecord>> PosePixelFrames(
    const CameraModel& camera, const Layout& layout,
    const std::vector<io::FrameObservation>& frames, const PixelPoseOptions& options,
    const std::string& source, const std::string& layout_name, std::string* error);

}  // namespace dockbench::workflow

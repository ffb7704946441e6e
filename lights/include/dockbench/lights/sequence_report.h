// A report over a sequence of frames (a clip): how many frames got a pose
// and with what status, how many lights each used, the residuals, the time,
// and the pose track with its frame-to-frame jumps. Footage without pose
// ground truth is judged by these: smoothness, residuals and identity.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dockbench/lights/frame.h"
#include "dockbench/pose/rigid3.h"

namespace dockbench::lights {

struct SequenceFrame {
  std::string name;
  FrameStatus status = FrameStatus::kNoConsistentAssignment;
  TrackingState tracking = TrackingState::kOff;
  int lights = 0;       // matched lights
  double rms_px = 0.0;  // reprojection RMS, when there is a pose
  std::optional<Rigid3d> cam_from_station;
  double time_ms = 0.0;  // detection + match
  // With a filter over the frames (pose --filter): its state's pose, when it
  // has one, and its normalised innovation squared with the dof (0: no
  // update this frame).
  bool filter = false;
  std::optional<Rigid3d> filtered_cam_from_station;
  double nis = 0.0;
  int nis_dof = 0;
};

SequenceFrame SequenceFrameFrom(const std::string& name, const FrameResult& result);

struct SequenceSummary {
  int frames = 0;
  std::map<std::string, int> statuses;  // by FrameStatusName, as reports print them
  std::map<int, int> lights_used;       // lights -> frames, over frames with a pose
  int with_pose = 0;
  double rms_median_px = 0.0, rms_p90_px = 0.0;
  // Between consecutive frames that both have a pose: the camera's position
  // in the station frame (mm) and the rotation (deg).
  int jumps = 0;
  double jump_median_mm = 0.0, jump_max_mm = 0.0;
  double turn_median_deg = 0.0, turn_max_deg = 0.0;
  double time_median_ms = 0.0, time_max_ms = 0.0;
  // With a filter: the same jumps and turns of its states, and its NIS
  // summed over the updates divided by their summed dof (1 when the stated
  // uncertainty is right).
  bool filter = false;
  int filtered = 0, filtered_jumps = 0, updates = 0;
  double filtered_jump_median_mm = 0.0, filtered_jump_max_mm = 0.0;
  double filtered_turn_median_deg = 0.0, filtered_turn_max_deg = 0.0;
  double nis_per_dof = 0.0;
};

SequenceSummary SummariseSequence(const std::vector<SequenceFrame>& frames);

// Writes report.md, track.csv and, when gnuplot is on the PATH and plots is
// set, track.png (position and yaw/pitch/roll against frame number; with a
// filter its track beside the per-frame one and its NIS) into dir.
bool FillSequenceReport(const std::string& dir, const std::string& title,
                        const std::vector<SequenceFrame>& frames, bool plots,
                        std::string* error);

// The frames from a source that hands each to `visit`, in order, each time
// it is called (twice: a SequenceLog's file, sequence_log.h), false and
// *error when it cannot: the report of a clip of any length, a few numbers
// a frame in memory.
using SequenceSource = std::function<bool(
    const std::function<void(const SequenceFrame&)>& visit, std::string* error)>;
bool FillSequenceReport(const std::string& dir, const std::string& title,
                        const SequenceSource& frames, bool plots, std::string* error);

}  // namespace dockbench::lights

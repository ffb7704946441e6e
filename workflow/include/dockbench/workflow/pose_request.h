// The request of `dockbench pose` (and of Python's estimate_pose,
// estimate_poses and LightPoser): where the frames come from and every
// option of the job, typed. Both front-ends set the options through one
// table (PoseOptionTable), so that an option has one flag, one keyword, one
// help text and one check.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "dockbench/lights/detect.h"
#include "dockbench/lights/frame.h"
#include "dockbench/peer/opencv_pnp.h"
#include "dockbench/pose/refine.h"
#include "dockbench/track/tracker.h"
#include "dockbench/workflow/option_table.h"

namespace dockbench::workflow {

// The solver of labelled pixels: dockbench's (RPnP + refinement) or, for
// comparison, one of OpenCV's.
enum class PoseSolver {
  kDockbench,
  kOpenCvIterative,
  kOpenCvEpnp,
  kOpenCvSqpnp,
  kOpenCvIppe
};
// "dockbench", "opencv-iterative", "opencv-epnp", "opencv-sqpnp", "opencv-ippe".
const char* PoseSolverName(PoseSolver solver);
// nullopt for dockbench's.
std::optional<peer::OpenCvPnpMethod> OpenCvMethodOf(PoseSolver solver);

// Interlaced video: pose on the whole frame or on one field.
enum class VideoField { kFrame, kEven, kOdd };
// "frame", "even", "odd".
const char* VideoFieldName(VideoField field);

// The runs an option acts in (OptionEntry::scope).
enum PoseScope : OptionScope {
  kLabelledPixels = 1,  // pose --pixels; Python estimate_pose(s)
  kCameraFrames = 2,    // pose --image/--images/--video; Python LightPoser
};

struct PoseOptions {
  // Both runs: a prior on the station's pitch and roll.
  std::optional<AttitudePrior> attitude_prior;
  // Labelled pixels.
  PoseSolver solver = PoseSolver::kDockbench;
  bool opencv_refine_lm = false;  // solvePnPRefineLM after an OpenCV solver
  bool refine = true;             // false: RPnP alone
  bool flip = true;               // add the mirrored planar-ambiguity candidates
  RobustLoss loss = RobustLoss::kNone;
  double loss_scale_px = 2.0;
  double pixel_sigma_px = 0.0;  // 0: estimated from the residuals
  double consistency_gate = 3.09;
  std::vector<int> axis_pair_ids;  // RPnP's rotation axis: two landmark ids
  // Camera frames.
  lights::ChannelMode channel = lights::ChannelMode::kAuto;
  int threshold_window_px = 0;  // Bradley-Roth window; 0: image size / 8
  double threshold_percent = 15.0;
  lights::MergeMethod merge = lights::MergeMethod::kDistance;
  // auto: the layout's light colour when every light has one a key knows,
  // a frame where it finds no light detected by the threshold; else off.
  lights::ColourKeyChoice colour_key = lights::ColourKeyChoice::kAuto;
  std::vector<int> roi;            // x, y, width, height; empty: the whole image
  double centroid_sigma_px = 0.0;  // 0: each blob's own estimate
  // Each blob's own estimate floored at this (lights/detect.h): what the
  // noise model leaves out of a real camera's centres. Applied when given,
  // to the per-frame pose and the filter alike; else each keeps its own
  // (the detector's 0.02 px, the filter's 0.25: track/tracker.h).
  double centroid_sigma_floor_px = 0.02;
  double shot_noise = 0.0;       // the sensor's, lights/detect.h
  double layout_sigma_mm = 0.0;  // how well the layout is known
  bool track = false;
  bool second_look = true;
  double max_unseen_per_seen = 0.25;  // lights/frame.h; negative: no check
  // lights/frame.h's max_ambiguous_offset and max_ambiguous_axis_deg;
  // negative: that test off.
  std::vector<double> max_ambiguous_spread = {0.10, 10.0};
  VideoField field = VideoField::kFrame;
  std::string survey_path;  // the station's survey: a navigation fix per frame
  // Both runs: the tracker over the frames (pose_filter.h, track/tracker.h),
  // the frames' rate, its motion model's noise and how long it coasts.
  bool filter = false;
  double fps = 0.0;
  double accel_noise_m_s2 = 0.5;
  double angular_accel_noise_deg_s2 = 30.0;
  track::MotionModel motion_model = track::MotionModel::kConstantVelocity;
  double manoeuvre_accel_m_s2 = 0.05;  // track/tracker.h's defaults
  double manoeuvre_angular_accel_deg_s2 = 1.0;
  double manoeuvre_time_s = 1.5;
  double max_coast_s = 1.0;

  // The flags of the options the caller gave (ApplyOption), whatever their
  // value: an option given to a run it does not act in is refused.
  std::set<std::string> given;

  // false and *error naming the option (its flag, or with by_keyword its
  // Python keyword) when one was given to a run it does not act in, or
  // cannot act with the others; the values' own ranges are checked where
  // they are used (PixelPoseOptionsOf, PipelineOptionsOf).
  bool Validate(PoseScope run, bool by_keyword, std::string* error) const;
};

// The table: every field of PoseOptions but `given`, in --help's order.
const OptionTable<PoseOptions>& PoseOptionTable();

// Where the frames of a command-line run come from.
enum class PoseSource { kPixels, kImage, kImages, kVideo };

// A `dockbench pose` run: its inputs and options.
struct PoseRequest {
  std::string camera_path, layout_path;
  PoseSource source = PoseSource::kPixels;
  std::string source_path;  // the pixels file, the image, the folder or glob, the video
  int frame_stride = 1;     // with a video: every Nth frame
  PoseOptions options;

  PoseScope scope() const {
    return source == PoseSource::kPixels ? kLabelledPixels : kCameraFrames;
  }
  bool Validate(std::string* error) const;
};

}  // namespace dockbench::workflow

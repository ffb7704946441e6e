// A filter over the station's light observations through a docking
// approach: an iterated error-state Kalman filter on SE(3) with a constant
// velocity model (or Singer's, whose accelerations are states too),
// updated straight from the lights' pixels.
//
// Why this filter: the station is fixed and the camera moves, so the state
// is the camera's pose in the station frame and its body rates (the
// vehicle's surge/sway/heave and turn rates in its own axes), which a
// constant-velocity model describes in the terms a vehicle moves in. The
// update is tightly coupled: each identified light's pixel, with its own
// sigma, through the full camera model (distortion, flat or dome port), so
// that 3, 2 or 1 light still corrects the state where a per-frame pose
// needs 4. It is iterated (Gauss-Newton on the prior plus the pixels,
// relinearised at each iterate): at close range a light's pixel is far from
// linear in the pose over the prior's spread, and one linearisation at the
// prediction would put the update where the linear model, not the camera,
// says. A fixed-lag Ceres smoother would also do; the filter's per-frame
// cost (one 12 x 12 update, 18 x 18 with Singer's model) and its covariance
// are what a vehicle needs, and the offline smoother (smoother.h) gives the
// recorded clip's best poses.
//
// Error state, 12: [0..2] rotation, a right increment of R_station_cam
// (radians, camera axes); [3..5] the camera's position in the station (mm);
// [6..8] angular rate (rad/s, camera axes); [9..11] velocity (mm/s, camera
// axes). Singer's model adds 6: [12..14] angular acceleration (rad/s^2) and
// [15..17] acceleration (mm/s^2), camera axes.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "dockbench/pose/camera.h"
#include "dockbench/pose/covariance.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/refine.h"
#include "dockbench/pose/rigid3.h"

namespace dockbench::track {

class TrackHistory;  // history.h

// The error state's covariance and increments: 12 or 18 (StateSize).
using StateMatrix = Eigen::MatrixXd;
using StateVector = Eigen::VectorXd;

enum class MotionModel {
  // The rates stay as they are; the acceleration is white (accel_noise).
  kConstantVelocity,
  // The accelerations are states that return to zero over manoeuvre_time_s
  // (a first-order Gauss-Markov process, Singer 1970), with white
  // acceleration on top: a vehicle's sway, heave and turns in a current or
  // under its controller change the rates smoothly over seconds, which a
  // constant-velocity model, at the frame rate, mistakes for a shock.
  kSinger,
};
const char* MotionModelName(MotionModel model);
// The error state's size under a model: 12 or 18.
int StateSize(MotionModel model);

struct TrackerOptions {
  // The motion model's white acceleration, as the sigma one second of it
  // adds to the velocity (m/s per sqrt(s); the continuous noise's density
  // is its square), linear and angular. A docking vehicle in a pool or at
  // sea: surge and sway change by a few tenths of a m/s in a second, yaw and
  // pitch oscillate by some tens of deg/s.
  double accel_noise_m_s2 = 0.5;
  double angular_accel_noise_deg_s2 = 30.0;
  // Singer's model: the accelerations' RMS (linear, angular) and their
  // correlation time (at least a millisecond: shorter, the accelerations
  // are white, the other model). Defaults for a vehicle oscillating with
  // periods of 5-20 s about its line (a few centimetres, a few degrees): the
  // white part above then covers what is left, buffeting and shocks.
  MotionModel motion_model = MotionModel::kConstantVelocity;
  double manoeuvre_accel_m_s2 = 0.05;
  double manoeuvre_angular_accel_deg_s2 = 1.0;
  double manoeuvre_time_s = 1.5;
  // The rates' sigma when a track starts (the pose's comes from the lights).
  double start_speed_sigma_m_s = 1.0;
  double start_rate_sigma_deg_s = 30.0;
  // A light's pixel sigma is its blob's, floored at sigma_floor_px, with
  // the pixel equivalent of layout_sigma_mm (how well the lights' positions
  // are known, 1-sigma per axis) at the light's predicted depth added in
  // quadrature: a drawing a few centimetres off is an error the pixels
  // carry, and a filter that did not know it would trust them too much.
  // That error is the same frame after frame, which white noise is not:
  // the filter's own covariance averages it down over a track. So the
  // state also carries the error's sensitivity to the lights' offsets (a
  // consider analysis, TrackState::layout_sensitivity), and what the
  // tracker states (TrackState::StatedCovariance, the NIS) includes them.
  double sigma_floor_px = 0.25;
  double layout_sigma_mm = 0.0;
  // The vehicle's pitch and roll of the station (R_cam_station, as the
  // per-frame refinement's prior: pose/refine.h), applied in every update:
  // with few lights and a drawing centimetres off, the rotation about a
  // weakly seen axis wanders at the motion model's rate without it.
  std::optional<AttitudePrior> attitude_prior;
  // A light's pixel passes when its innovation's Mahalanobis distance
  // squared is within the chi-square (2 dof) quantile of this probability.
  double gate_probability = 0.999;
  // Without an accepted light for longer than this the track is lost.
  double max_coast_s = 1.0;
  // Gauss-Newton iterations of one update, and the step (in sigmas of the
  // prior) under which it has converged.
  int max_iterations = 6;
  double convergence_sigmas = 1e-3;
  // A track that explains fewer than half of a frame's blobs while the
  // frame's start pose (the per-frame pipeline's) lies outside its gate
  // (6-dof Mahalanobis beyond the gate_probability quantile), in this many
  // consecutive frames, restarts from that pose.
  int restart_after_frames = 3;
  // An ambiguous frame with no track yet starts one hypothesis per start
  // pose; the frames that follow decide between them when one explains
  // them better than every other by decide_chi2 (the summed Mahalanobis
  // distances, each unexplained blob and unseen light counted at the gate),
  // within max_deciding_s, else the hypotheses are dropped.
  double decide_chi2 = 13.8;
  double max_deciding_s = 2.0;

  // Every field finite and in range; *error names the field.
  bool Validate(std::string* error) const;
};

// A measured light centre. light_id >= 0: the light it is (labels, or the
// matcher's at a start); -1: a blob whose identity the prediction decides.
struct TrackBlob {
  Eigen::Vector2d pixel_px = Eigen::Vector2d::Zero();
  double sigma_px = 1.0;
  int light_id = -1;
};

struct TrackFrame {
  double time_s = 0.0;
  std::vector<TrackBlob> blobs;
  // The blobs' ids are the user's (a pixels file): associated by id and
  // gated, not re-associated by the prediction.
  bool ids_given = false;
  // The per-frame pipeline's unambiguous pose of this frame (>= 4 lights),
  // when it has one: the start of a track, and the restart of a diverged one.
  std::optional<Rigid3d> start_pose;
  // Its covariance (covariance.h's order and convention), which the test
  // of a diverged track adds to the prediction's; without it the
  // prediction's alone, which is stricter.
  std::optional<Matrix6d> start_covariance;
  // An ambiguous frame's poses, best first (no start_pose then): with no
  // track, each starts a hypothesis for the next frames to decide.
  std::vector<Rigid3d> start_alternatives;
};

enum class TrackStatus {
  kInitialising,  // no track yet, and this frame cannot start one (or the
                  // frames are deciding between start hypotheses)
  kStarted,       // the track started (or restarted) at this frame
  kTracking,      // updated by at least one light
  kCoasting,      // predicted only: no light passed (within max_coast_s)
  kLost,          // no light for longer than max_coast_s: the track ended
  kInvalidTime,   // the frame's time is not finite or not after the last
                  // frame's; the frame is skipped, the state kept
};
const char* TrackStatusName(TrackStatus status);
std::ostream& operator<<(std::ostream& out, TrackStatus status);

// The state at a frame's time.
struct TrackState {
  double time_s = 0.0;
  Eigen::Matrix3d R_station_cam = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_station_cam_mm =
      Eigen::Vector3d::Zero();                            // the camera in the station
  Eigen::Vector3d w_cam_rad_s = Eigen::Vector3d::Zero();  // camera axes
  Eigen::Vector3d v_cam_mm_s = Eigen::Vector3d::Zero();   // camera axes
  // Singer's model's (zero under the constant-velocity model).
  Eigen::Vector3d alpha_cam_rad_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_cam_mm_s2 = Eigen::Vector3d::Zero();
  // The filter's covariance of the error state above (12 x 12 or 18 x 18:
  // the state's size): what weighs and gates the lights.
  StateMatrix covariance = StateMatrix::Zero(12, 12);
  int size() const { return static_cast<int>(covariance.rows()); }
  // With TrackerOptions::layout_sigma_mm > 0 (empty otherwise), a consider
  // analysis of the layout's error: the error's covariance from the pixels'
  // noise and the motion alone, and its sensitivity to the lights' offsets
  // in units of layout_sigma_mm (3 columns per light, the layout's order:
  // d error / d (offset / sigma)). A record of the history (history.h)
  // keeps of them only its update's share S S^T, as a square root
  // in layout_sensitivity, which the smoother adds to its covariance.
  // The offsets are not estimated: the filter runs as it would without
  // them; estimating them, or weighing by their correlation (a
  // Schmidt-Kalman filter), was tried and made the covariance shrink below
  // the errors (docs/tracking.md, "The layout's error").
  Eigen::MatrixXd noise_covariance;
  Eigen::MatrixXd layout_sensitivity;
  // Whether the state carries the consider analysis (both parts).
  bool ConsidersLayout() const {
    return layout_sensitivity.cols() > 0 && noise_covariance.rows() == size();
  }
  // What the tracker states of the error: noise_covariance plus the
  // offsets' share (S S^T) when there are offsets; else covariance.
  StateMatrix StatedCovariance() const;

  Rigid3d CamFromStation() const;
  // The pose's covariance (StatedCovariance's) in covariance.h's order and
  // convention (a left increment of R_cam_station, then t_cam_station_mm).
  Matrix6d CamFromStationCovariance() const;
};

// What became of one light this frame.
struct LightUse {
  int light_id = -1;
  int blob = -1;  // index into the frame's blobs; -1: predicted, no blob
  Eigen::Vector2d pixel_px = Eigen::Vector2d::Zero();      // measured
  Eigen::Vector2d predicted_px = Eigen::Vector2d::Zero();  // before the update
  double mahalanobis_sq = 0.0;  // of its innovation at the prediction
  bool used = false;            // false: failed the gate (named, not averaged in)
};

struct TrackStep {
  TrackStatus status = TrackStatus::kInitialising;
  std::string message;  // why, for kInvalidTime, kLost and restarts
  bool has_state = false;
  TrackState state;                     // after the update
  std::vector<LightUse> lights;         // associated blobs, used or rejected
  std::vector<int> unassociated_blobs;  // blobs no light's gate took
  // Normalised innovation squared of the used lights at the prediction
  // (against the stated covariance and the lights' offsets, when the layout
  // has an error), and its degrees of freedom (2 per light); 0 dof when
  // nothing was used.
  double nis = 0.0;
  int nis_dof = 0;
  int iterations = 0;
  double since_update_s = 0.0;  // time since the last frame with a used light
};

// Where the track puts a light at a time: its pixel and the pixel's
// covariance from the state's (H P H^T), for a look where a detection missed it.
struct PredictedLight {
  int light_id = -1;
  Eigen::Vector2d pixel_px = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  double depth_mm = 0.0;
};

// For the offline smoother: one frame's prediction, the update and the
// transition that led to it.
struct TrackRecord {
  bool starts_segment = false;  // a start or restart: nothing before it counts
  bool skipped = false;         // kInvalidTime, kInitialising or kLost: no state
  TrackState predicted, updated;
  // From the previous record's update; empty at a start or a skipped frame,
  // where the smoother does not use it.
  StateMatrix transition;
};

class Tracker {
 public:
  // Errors name the field (options) or the camera's or layout's problem.
  static std::optional<Tracker> Create(const CameraModel& camera, const Layout& layout,
                                       const TrackerOptions& options, std::string* error);
  TrackStep Step(const TrackFrame& frame);
  // The layout's lights in front of the camera at time_s, as the track
  // predicts them (nothing without a track, or at a time not after the
  // last frame's); the state is not changed.
  std::vector<PredictedLight> PredictLights(double time_s) const;
  // With keep_history, every step's record, for Smooth (smoother.h); or
  // into a file (history.h) for SmoothHistory, the caller's to keep.
  void KeepHistory(bool keep) { keep_history_ = keep; }
  void RecordTo(TrackHistory* history) { history_file_ = history; }
  // False when recording into the file failed (the smoother cannot run).
  bool history_ok() const { return history_ok_; }
  const std::vector<TrackRecord>& history() const { return history_; }
  bool tracking() const { return state_.has_value(); }
  const std::optional<TrackState>& state() const { return state_; }
  const CameraModel& camera() const { return camera_; }
  const Layout& layout() const { return layout_; }
  const TrackerOptions& options() const { return options_; }

 private:
  Tracker(CameraModel camera, Layout layout, TrackerOptions options)
      : camera_(std::move(camera)), layout_(std::move(layout)), options_(options) {}
  TrackStep Start(const TrackFrame& frame, const Rigid3d& pose, const std::string& why);
  // Ambiguous starts (deciding.cpp).
  TrackStep BeginDeciding(const TrackFrame& frame);
  TrackStep Decide(const TrackFrame& frame, double dt_s);
  TrackStep Continue(const TrackFrame& frame, double dt_s);
  bool StartPoseDisagrees(const TrackState& predicted, const TrackFrame& frame) const;
  void Record(const TrackRecord& record);
  void RecordStart(const TrackState& predicted,
                   const TrackState& updated);  // a segment's first
  void RecordSkipped();                         // a frame without a state

  CameraModel camera_;
  Layout layout_;
  TrackerOptions options_;
  std::optional<TrackState> state_;
  std::optional<double> last_time_s_;
  double last_update_s_ = 0.0;
  int disagreeing_frames_ = 0;
  // The start hypotheses being decided between: each one's state, and the
  // cost of the frames so far (deciding.cpp).
  struct Hypothesis {
    TrackState state;
    double cost = 0.0;
    double last_update_s = 0.0;
  };
  std::vector<Hypothesis> hypotheses_;
  double deciding_since_s_ = 0.0;
  int deciding_frames_ = 0;
  bool keep_history_ = false;
  std::vector<TrackRecord> history_;
  TrackHistory* history_file_ = nullptr;
  bool history_ok_ = true;
};

}  // namespace dockbench::track

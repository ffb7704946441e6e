// Ambiguous starts: with no track, an ambiguous frame (the planar ring's
// mirrored pose at range, a symmetric ring's relabelings the cue could not
// tell apart) starts one hypothesis per pose, and the frames after it
// decide. A wrong hypothesis predicts the lights where the next frames do
// not put them as the viewpoint changes, or puts the station at a pitch and
// roll the attitude prior disfavours; each frame costs every hypothesis its
// innovation's Mahalanobis distance (lights and prior), with each blob it leaves
// unexplained and each light it puts in view unseen counted at the gate, so that
// explaining fewer blobs is not cheaper. The first to lead every other by
// decide_chi2 becomes the track; hypotheses that far behind the best are
// dropped as they fall behind.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "association.h"
#include "dockbench/track/tracker.h"
#include "light_update.h"
#include "motion.h"
#include "start.h"

namespace dockbench::track {
namespace {

// Two start poses the same to a millimetre and a thousandth of a radian
// are one hypothesis.
bool SamePose(const TrackState& a, const TrackState& b) {
  const Eigen::AngleAxisd turn(a.R_station_cam.transpose() * b.R_station_cam);
  return (a.p_station_cam_mm - b.p_station_cam_mm).norm() < 1.0 &&
         std::abs(turn.angle()) < 1e-3;
}

}  // namespace

TrackStep Tracker::BeginDeciding(const TrackFrame& frame) {
  // A labelled frame keeps its ids (its ambiguity is the pose's); else each
  // hypothesis's prediction names the blobs, not the best one's assignment.
  TrackFrame unnamed = frame;
  if (!frame.ids_given)
    for (TrackBlob& b : unnamed.blobs) b.light_id = -1;
  hypotheses_.clear();
  for (const Rigid3d& pose : frame.start_alternatives) {
    internal::StartResult start =
        internal::StartAt(camera_, layout_, options_, unnamed, pose, frame.ids_given);
    if (!start.update.ok) continue;
    bool known = false;
    for (const Hypothesis& h : hypotheses_)
      known = known || SamePose(h.state, start.update.state);
    if (!known) hypotheses_.push_back({start.update.state, 0.0, frame.time_s});
  }
  TrackStep step;
  step.status = TrackStatus::kInitialising;
  deciding_since_s_ = frame.time_s;
  deciding_frames_ = 1;
  if (hypotheses_.size() == 1) {
    // The others' lights gave no state: this frame has decided.
    const Hypothesis only = hypotheses_.front();
    hypotheses_.clear();
    return Start(frame, only.state.CamFromStation(),
                 "started: of the frame's " +
                     std::to_string(frame.start_alternatives.size()) +
                     " start poses only one's lights gave a state");
  }
  step.message = hypotheses_.empty()
                     ? "no track: the ambiguous frame's start poses gave no state"
                     : "no track yet: deciding between " +
                           std::to_string(hypotheses_.size()) + " start poses";
  RecordSkipped();
  return step;
}

TrackStep Tracker::Decide(const TrackFrame& frame, double dt_s) {
  const double gate_sq = internal::ChiSquareAt(2, options_.gate_probability);
  double best_cost = HUGE_VAL;
  for (Hypothesis& h : hypotheses_) {
    const internal::Prediction prediction = internal::Predict(h.state, dt_s, options_);
    const internal::Association a = internal::Associate(
        camera_, layout_, prediction.state, frame, frame.ids_given, gate_sq, options_);
    int in_view = 0;
    for (const Landmark& l : layout_.landmarks) {
      Eigen::Vector2d pixel;
      internal::PoseJacobian unused;
      in_view += internal::PredictPixel(camera_, prediction.state,
                                        l.position_in_station_mm, &pixel, &unused) &&
                 camera_.InImage(pixel);
    }
    const int used = static_cast<int>(a.measurements.size());
    double cost = gate_sq * (static_cast<int>(frame.blobs.size()) - used +
                             std::max(0, in_view - used));
    h.state = prediction.state;
    internal::UpdateResult u;
    if (used > 0)
      u = internal::IteratedUpdate(camera_, prediction.state, a.measurements, options_);
    if (u.ok) {
      // The innovation's Mahalanobis distance, lights and attitude prior
      // jointly (a relabeling the prior's pitch and roll disfavour costs
      // that in every frame).
      cost += u.joint_nis;
      h.state = u.state;
      h.last_update_s = frame.time_s;
    } else {
      for (const LightUse& use : a.lights)
        if (use.used) cost += use.mahalanobis_sq;
    }
    h.cost += cost;
    best_cost = std::min(best_cost, h.cost);
  }
  ++deciding_frames_;
  const std::size_t before = hypotheses_.size();
  hypotheses_.erase(std::remove_if(hypotheses_.begin(), hypotheses_.end(),
                                   [&](const Hypothesis& h) {
                                     return h.cost > best_cost + options_.decide_chi2;
                                   }),
                    hypotheses_.end());
  TrackStep step;
  step.status = TrackStatus::kInitialising;
  if (hypotheses_.size() == 1) {
    // The winner's state from its own predictions and updates so far; this
    // frame starts its track (for the smoother, a segment of its own).
    const Hypothesis winner = hypotheses_.front();
    hypotheses_.clear();
    state_ = winner.state;
    last_update_s_ = winner.last_update_s;
    disagreeing_frames_ = 0;
    std::ostringstream why;
    why << "started: " << deciding_frames_ << " frames decided between " << before
        << " start poses";
    step.status = TrackStatus::kStarted;
    step.message = why.str();
    step.has_state = true;
    step.state = winner.state;
    step.since_update_s = frame.time_s - last_update_s_;
    RecordStart(winner.state, winner.state);
    return step;
  }
  if (frame.time_s - deciding_since_s_ > options_.max_deciding_s) {
    step.message = "no track: " + std::to_string(deciding_frames_) +
                   " frames did not decide between " +
                   std::to_string(hypotheses_.size()) +
                   " start poses; waiting for an unambiguous frame";
    hypotheses_.clear();
  } else {
    step.message = "no track yet: deciding between " +
                   std::to_string(hypotheses_.size()) + " start poses";
  }
  RecordSkipped();
  return step;
}

}  // namespace dockbench::track

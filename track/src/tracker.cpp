#include "dockbench/track/tracker.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

#include "association.h"
#include "dockbench/pose/chi_square.h"
#include "dockbench/track/history.h"
#include "light_update.h"
#include "motion.h"
#include "start.h"

namespace dockbench::track {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// d(cam_from_station error, covariance.h's order) / d(pose part of the
// error state): R_cam_station = Exp(-dtheta) R^T, t = -R_cam_station p.
Matrix6d CamFromStationJacobian(const TrackState& x) {
  const Eigen::Matrix3d Rt = x.R_station_cam.transpose();
  const Eigen::Vector3d t = -Rt * x.p_station_cam_mm;
  Matrix6d J = Matrix6d::Zero();
  J.block<3, 3>(0, 0) = -Eigen::Matrix3d::Identity();
  J.block<3, 3>(3, 0) = internal::Skew(t);
  J.block<3, 3>(3, 3) = -Rt;
  return J;
}

std::string Seconds(double s) {
  std::ostringstream out;
  out.precision(6);
  out << s << " s";
  return out.str();
}

}  // namespace

namespace internal {

// The chi-square quantile of probability p (exact for 2 dof), else
// pose/chi_square.h's at the normal deviate of p, found by bisection.
double ChiSquareAt(int dof, double p) {
  if (dof == 2) return -2.0 * std::log1p(-p);
  double lo = 0.0, hi = 10.0;
  for (int i = 0; i < 80; ++i) {
    const double z = 0.5 * (lo + hi);
    (0.5 * std::erfc(z / std::sqrt(2.0)) > 1.0 - p ? lo : hi) = z;
  }
  return ChiSquareQuantile(dof, 0.5 * (lo + hi));
}

StartResult StartAt(const CameraModel& camera, const Layout& layout,
                    const TrackerOptions& options, const TrackFrame& frame,
                    const Rigid3d& pose, bool by_ids) {
  StartResult r;
  TrackState& prior = r.prior;
  prior.time_s = frame.time_s;
  prior.R_station_cam = pose.rotation.transpose();
  prior.p_station_cam_mm = -prior.R_station_cam * pose.translation;
  // A loose prior around the start pose: the start frame's lights decide.
  const double range_mm = pose.translation.norm();
  const int n = StateSize(options.motion_model);
  StateVector sigma(n);
  sigma.head<12>() << Eigen::Vector3d::Constant(0.1),
      Eigen::Vector3d::Constant(100.0 + 0.1 * range_mm),
      Eigen::Vector3d::Constant(kDegToRad * options.start_rate_sigma_deg_s),
      Eigen::Vector3d::Constant(1000.0 * options.start_speed_sigma_m_s);
  // Singer's accelerations start at their stationary spread.
  if (n == 18)
    sigma.tail<6>() << Eigen::Vector3d::Constant(kDegToRad *
                                                 options.manoeuvre_angular_accel_deg_s2),
        Eigen::Vector3d::Constant(1000.0 * options.manoeuvre_accel_m_s2);
  prior.covariance = sigma.array().square().matrix().asDiagonal();
  // The consider analysis (TrackState::layout_sensitivity): the loose prior
  // owes nothing to the lights' offsets yet.
  if (options.layout_sigma_mm > 0.0) {
    prior.noise_covariance = prior.covariance;
    prior.layout_sensitivity.setZero(n, 3 * static_cast<int>(layout.landmarks.size()));
  }
  const double gate_sq = ChiSquareAt(2, options.gate_probability);
  r.association = Associate(camera, layout, prior, frame, by_ids, gate_sq, options);
  if (!r.association.measurements.empty())
    r.update = IteratedUpdate(camera, prior, r.association.measurements, options);
  return r;
}

}  // namespace internal

const char* TrackStatusName(TrackStatus status) {
  switch (status) {
    case TrackStatus::kInitialising:
      return "initialising";
    case TrackStatus::kStarted:
      return "started";
    case TrackStatus::kTracking:
      return "tracking";
    case TrackStatus::kCoasting:
      return "coasting";
    case TrackStatus::kLost:
      return "lost";
    case TrackStatus::kInvalidTime:
      return "invalid_time";
  }
  return "unknown";
}

std::ostream& operator<<(std::ostream& out, TrackStatus status) {
  return out << TrackStatusName(status);
}

const char* MotionModelName(MotionModel model) {
  switch (model) {
    case MotionModel::kConstantVelocity:
      return "constant-velocity";
    case MotionModel::kSinger:
      return "singer";
  }
  return "unknown";
}

int StateSize(MotionModel model) { return model == MotionModel::kSinger ? 18 : 12; }

bool TrackerOptions::Validate(std::string* error) const {
  auto fail = [&](const char* why) {
    *error = why;
    return false;
  };
  auto in = [](double v, double lo, double hi) {
    return std::isfinite(v) && v > lo && v <= hi;
  };
  if (!in(accel_noise_m_s2, 0.0, 1000.0))
    return fail("accel_noise_m_s2: must be > 0 and at most 1000 m/s^2");
  if (!in(angular_accel_noise_deg_s2, 0.0, 1e5))
    return fail("angular_accel_noise_deg_s2: must be > 0 and at most 1e5 deg/s^2");
  if (motion_model != MotionModel::kConstantVelocity &&
      motion_model != MotionModel::kSinger)
    return fail("motion_model: not a model");
  if (!in(manoeuvre_accel_m_s2, 0.0, 1000.0))
    return fail("manoeuvre_accel_m_s2: must be > 0 and at most 1000 m/s^2");
  if (!in(manoeuvre_angular_accel_deg_s2, 0.0, 1e5))
    return fail("manoeuvre_angular_accel_deg_s2: must be > 0 and at most 1e5 deg/s^2");
  // Shorter than a millisecond the accelerations are white (the other
  // model), and the step's integrals overflow.
  if (!(manoeuvre_time_s >= 1e-3 && manoeuvre_time_s <= 3600.0))
    return fail("manoeuvre_time_s: must be in [0.001, 3600] s");
  if (!in(start_speed_sigma_m_s, 0.0, 1000.0))
    return fail("start_speed_sigma_m_s: must be > 0 and at most 1000 m/s");
  if (!in(start_rate_sigma_deg_s, 0.0, 1e5))
    return fail("start_rate_sigma_deg_s: must be > 0 and at most 1e5 deg/s");
  // As the detector's floor and --centroid-sigma-floor: one range for one number.
  if (!(sigma_floor_px >= 0.0 && sigma_floor_px < 100.0))
    return fail("sigma_floor_px: must be in [0, 100) px");
  if (!(layout_sigma_mm >= 0.0 && layout_sigma_mm <= 1e4))
    return fail("layout_sigma_mm: must be in [0, 10000] mm");
  if (attitude_prior &&
      !(std::isfinite(attitude_prior->pitch_deg) &&
        std::isfinite(attitude_prior->roll_deg) && attitude_prior->sigma_deg > 0.0 &&
        attitude_prior->sigma_deg <= 180.0))
    return fail("attitude_prior: finite angles and a sigma in (0, 180] deg");
  if (!(gate_probability > 0.5 && gate_probability < 1.0 - 1e-12))
    return fail("gate_probability: must be in (0.5, 1)");
  if (!in(max_coast_s, 0.0, 3600.0))
    return fail("max_coast_s: must be > 0 and at most 3600 s");
  if (max_iterations < 1 || max_iterations > 100)
    return fail("max_iterations: must be in [1, 100]");
  if (!in(convergence_sigmas, 0.0, 1.0))
    return fail("convergence_sigmas: must be in (0, 1]");
  if (restart_after_frames < 1 || restart_after_frames > 1000000)
    return fail("restart_after_frames: must be in [1, 1e6]");
  if (!in(decide_chi2, 0.0, 1e6)) return fail("decide_chi2: must be > 0 and at most 1e6");
  if (!in(max_deciding_s, 0.0, 3600.0))
    return fail("max_deciding_s: must be > 0 and at most 3600 s");
  return true;
}

Rigid3d TrackState::CamFromStation() const {
  Rigid3d out;
  out.rotation = R_station_cam.transpose();
  out.translation = -out.rotation * p_station_cam_mm;
  return out;
}

StateMatrix TrackState::StatedCovariance() const {
  if (!ConsidersLayout()) return covariance;
  const StateMatrix stated =
      noise_covariance + layout_sensitivity * layout_sensitivity.transpose();
  return 0.5 * (stated + stated.transpose());
}

Matrix6d TrackState::CamFromStationCovariance() const {
  const Matrix6d J = CamFromStationJacobian(*this);
  return J * StatedCovariance().topLeftCorner<6, 6>() * J.transpose();
}

std::optional<Tracker> Tracker::Create(const CameraModel& camera, const Layout& layout,
                                       const TrackerOptions& options,
                                       std::string* error) {
  std::string why;
  if (!options.Validate(&why)) {
    *error = "tracker: " + why;
    return std::nullopt;
  }
  if (!camera.Validate(&why)) {
    *error = "camera: " + why;
    return std::nullopt;
  }
  if (!layout.Validate(&why)) {
    *error = "layout: " + why;
    return std::nullopt;
  }
  return Tracker(camera, layout, options);
}

TrackStep Tracker::Step(const TrackFrame& frame) {
  TrackStep step;
  const double t = frame.time_s;
  if (!std::isfinite(t) || (last_time_s_ && !(t > *last_time_s_))) {
    step.status = TrackStatus::kInvalidTime;
    step.message = !std::isfinite(t)
                       ? "the frame's time is not finite; frame skipped, track kept"
                       : "time " + Seconds(t) + " is not after the last frame's " +
                             Seconds(*last_time_s_) + "; frame skipped, track kept";
    step.has_state = state_.has_value();
    if (state_) step.state = *state_;
    RecordSkipped();
    return step;
  }
  const double dt = last_time_s_ ? t - *last_time_s_ : 0.0;
  last_time_s_ = t;
  if (state_) return Continue(frame, dt);
  if (frame.start_pose) {
    const bool was_deciding = !hypotheses_.empty();
    hypotheses_.clear();
    return Start(frame, *frame.start_pose,
                 was_deciding
                     ? "started at an unambiguous frame; the start hypotheses dropped"
                     : "");
  }
  if (!hypotheses_.empty()) return Decide(frame, dt);
  if (frame.start_alternatives.size() >= 2) return BeginDeciding(frame);
  step.status = TrackStatus::kInitialising;
  step.message = "no track: waiting for a frame with an unambiguous pose";
  RecordSkipped();
  return step;
}

TrackStep Tracker::Start(const TrackFrame& frame, const Rigid3d& pose,
                         const std::string& why) {
  TrackStep step;
  // The pipeline's ids when it gives them; else the start pose's
  // prediction names the blobs, nearest pairs first.
  bool by_ids = false;
  for (const TrackBlob& b : frame.blobs) by_ids = by_ids || b.light_id >= 0;
  internal::StartResult start =
      internal::StartAt(camera_, layout_, options_, frame, pose, by_ids);
  const internal::UpdateResult& u = start.update;
  internal::Association& a = start.association;
  if (!u.ok) {
    state_.reset();
    step.status = TrackStatus::kInitialising;
    step.message = "the start pose's lights did not give a state";
    RecordSkipped();
    return step;
  }
  state_ = u.state;
  last_update_s_ = frame.time_s;
  disagreeing_frames_ = 0;
  step.status = TrackStatus::kStarted;
  step.message = why;
  step.has_state = true;
  step.state = u.state;
  step.lights = std::move(a.lights);
  step.unassociated_blobs = std::move(a.unassociated_blobs);
  step.iterations = u.iterations;
  RecordStart(start.prior, u.state);
  return step;
}

void Tracker::RecordStart(const TrackState& predicted, const TrackState& updated) {
  TrackRecord record;
  record.starts_segment = true;
  record.predicted = predicted;
  record.updated = updated;
  Record(record);
}

std::vector<PredictedLight> Tracker::PredictLights(double time_s) const {
  std::vector<PredictedLight> out;
  if (!state_ || !last_time_s_ || !(time_s > *last_time_s_)) return out;
  const TrackState x = internal::Predict(*state_, time_s - *last_time_s_, options_).state;
  for (const Landmark& l : layout_.landmarks) {
    PredictedLight p;
    p.light_id = l.id;
    if (internal::PredictLightAt(camera_, x, l.position_in_station_mm, &p))
      out.push_back(p);
  }
  return out;
}

bool Tracker::StartPoseDisagrees(const TrackState& predicted,
                                 const TrackFrame& frame) const {
  const Rigid3d& pose = *frame.start_pose;
  TrackState start = predicted;
  start.R_station_cam = pose.rotation.transpose();
  start.p_station_cam_mm = -start.R_station_cam * pose.translation;
  const Eigen::Matrix<double, 6, 1> d = internal::Difference(start, predicted).head<6>();
  Matrix6d covariance = predicted.covariance.topLeftCorner<6, 6>();
  if (frame.start_covariance) {
    // Into the error state: the inverse of CamFromStationJacobian.
    const Matrix6d J_inv = CamFromStationJacobian(predicted).inverse();
    covariance += J_inv * *frame.start_covariance * J_inv.transpose();
  }
  const Eigen::LDLT<Matrix6d> ldlt(covariance);
  const double d2 = d.dot(ldlt.solve(d));
  return !(d2 <= internal::ChiSquareAt(6, options_.gate_probability));
}

TrackStep Tracker::Continue(const TrackFrame& frame, double dt) {
  const internal::Prediction prediction = internal::Predict(*state_, dt, options_);
  TrackStep step;
  const double gate_sq = internal::ChiSquareAt(2, options_.gate_probability);
  internal::Association a = internal::Associate(camera_, layout_, prediction.state, frame,
                                                frame.ids_given, gate_sq, options_);
  // A diverged track explains few of the frame's blobs, and the per-frame
  // pose lies outside its gate; either alone is not enough (a per-frame
  // pose flipped by the planar ambiguity at range, a frame of reflections).
  const bool explains = 2 * a.measurements.size() >= frame.blobs.size();
  if (frame.start_pose && !explains && StartPoseDisagrees(prediction.state, frame))
    ++disagreeing_frames_;
  else
    disagreeing_frames_ = 0;
  if (disagreeing_frames_ >= options_.restart_after_frames)
    return Start(frame, *frame.start_pose,
                 "restarted: the track explained fewer than half of the blobs and the "
                 "per-frame pose was outside its gate in " +
                     std::to_string(disagreeing_frames_) + " consecutive frames");
  internal::UpdateResult u;
  if (!a.measurements.empty())
    u = internal::IteratedUpdate(camera_, prediction.state, a.measurements, options_);
  step.lights = std::move(a.lights);
  step.unassociated_blobs = std::move(a.unassociated_blobs);
  TrackRecord record;
  record.predicted = prediction.state;
  record.transition = prediction.transition;
  if (u.ok) {
    state_ = u.state;
    last_update_s_ = frame.time_s;
    step.status = TrackStatus::kTracking;
    step.nis = u.nis;
    step.nis_dof = 2 * static_cast<int>(a.measurements.size());
    step.iterations = u.iterations;
  } else {
    for (LightUse& use : step.lights) use.used = false;
    state_ = prediction.state;
    step.status = TrackStatus::kCoasting;
  }
  step.since_update_s = frame.time_s - last_update_s_;
  if (step.since_update_s > options_.max_coast_s) {
    step.status = TrackStatus::kLost;
    step.message = "no light for " + Seconds(step.since_update_s) + ", more than " +
                   Seconds(options_.max_coast_s) + ": track lost";
    state_.reset();
    record.skipped = true;
    Record(record);
    return step;
  }
  step.has_state = true;
  step.state = *state_;
  record.updated = *state_;
  Record(record);
  return step;
}

void Tracker::Record(const TrackRecord& full) {
  if (!keep_history_ && !(history_file_ && history_ok_)) return;
  // The smoother reads the filter's covariances and, of the consider
  // analysis, the update's share S S^T only (history.h): a square root of
  // the state's size, not the noise's covariance and S's 3 columns a light
  // for both states.
  TrackRecord record = full;
  for (TrackState* x : {&record.predicted, &record.updated})
    x->noise_covariance.resize(0, 0);
  record.predicted.layout_sensitivity.resize(record.predicted.size(), 0);
  if (record.updated.layout_sensitivity.cols() > 0) {
    const StateMatrix share =
        record.updated.layout_sensitivity * record.updated.layout_sensitivity.transpose();
    const Eigen::SelfAdjointEigenSolver<StateMatrix> eigen(0.5 *
                                                           (share + share.transpose()));
    record.updated.layout_sensitivity =
        eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  }
  if (keep_history_) history_.push_back(record);
  if (history_file_ && history_ok_) history_ok_ = history_file_->Add(record);
}

void Tracker::RecordSkipped() {
  TrackRecord skipped;
  skipped.skipped = true;
  Record(skipped);
}

}  // namespace dockbench::track

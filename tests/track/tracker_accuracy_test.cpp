// The tracker's accuracy and honesty against truth, statistics over many
// frames (the slow suite: minutes under the sanitizers): the model's own
// motion (NIS and 1-sigma coverage), the smoother, a docking approach down
// to contact (against the per-frame pose, with few lights, coasting and
// loss), named by the prediction, through a dome port.
#include <gtest/gtest.h>

#include <cmath>

#include "dockbench/pose/estimate.h"
#include "dockbench/track/smoother.h"
#include "dockbench/track/tracker.h"
#include "test_random.h"
#include "tracker_common.h"

namespace dockbench::track {
namespace {

using test_common::MakeTracker;
using test_common::PoolCamera;
using test_common::PoolLayout;
using test_common::PoseError;
using track_sim::TruthFrame;

struct Consistency {
  double nis_sum = 0.0, dof_sum = 0.0;
  int inside = 0, components = 0;
  double position_sq_mm2 = 0.0;
  int states = 0;
  double position_rms_mm() const { return std::sqrt(position_sq_mm2 / states); }
};

// Runs of the model's own motion with the model's noise: the filter is then
// the optimal one, and its NIS and its errors must be what it says.
// layout_error_mm > 0: each run's tracker is given the layout with every
// light moved by that 1-sigma per axis (a drawing), and told so
// (layout_sigma_mm); the pixels come from the true layout.
// With a manoeuvre the truth has Singer's accelerations too, and the filter
// runs `model` with the manoeuvre's parameters.
Consistency RunModelMotion(int runs, int frames, double sigma_px, bool smooth,
                           const CameraModel& camera, double layout_error_mm = 0.0,
                           MotionModel model = MotionModel::kConstantVelocity,
                           const track_sim::Manoeuvre& manoeuvre = {}) {
  TrackerOptions options;
  options.layout_sigma_mm = layout_error_mm;
  options.motion_model = model;
  if (manoeuvre.accel_m_s2 > 0.0) {
    options.manoeuvre_accel_m_s2 = manoeuvre.accel_m_s2;
    options.manoeuvre_angular_accel_deg_s2 = manoeuvre.angular_deg_s2;
    options.manoeuvre_time_s = manoeuvre.time_s;
  }
  options.accel_noise_m_s2 = 0.1;
  options.angular_accel_noise_deg_s2 = 2.0;
  // The start's rates drawn from the filter's start sigmas (its rates start
  // at zero): a start that knows better than it says would read as a
  // conservative filter.
  options.start_speed_sigma_m_s = 0.1;
  options.start_rate_sigma_deg_s = 2.0;
  Consistency c;
  auto rng = test_random::TestRng();
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int run = 0; run < runs; ++run) {
    const double sv = 1000.0 * options.start_speed_sigma_m_s;
    const double sw = options.start_rate_sigma_deg_s * M_PI / 180.0;
    const Eigen::Vector3d v0{sv * n01(rng), sv * n01(rng), sv * n01(rng)};
    const Eigen::Vector3d w0{sw * n01(rng), sw * n01(rng), sw * n01(rng)};
    const auto truth = track_sim::RandomWalk(rng, frames, 30.0, options.accel_noise_m_s2,
                                             options.angular_accel_noise_deg_s2,
                                             {120.0, -80.0, -6000.0}, v0, w0, manoeuvre);
    Layout drawing = PoolLayout();
    for (Landmark& l : drawing.landmarks)
      if (layout_error_mm > 0.0)  // the other tests' draws unchanged
        l.position_in_station_mm +=
            layout_error_mm * Eigen::Vector3d{n01(rng), n01(rng), n01(rng)};
    Tracker tracker = MakeTracker(options, camera, drawing);
    tracker.KeepHistory(smooth);
    std::vector<TrackStep> steps;
    for (std::size_t k = 0; k < truth.size(); ++k) {
      TrackFrame f =
          track_sim::Observe(camera, PoolLayout(), truth[k], sigma_px, rng, true);
      if (k == 0) f.start_pose = truth[k].CamFromStation();
      steps.push_back(tracker.Step(f));
    }
    const auto smoothed = Smooth(tracker.history());
    for (std::size_t k = 10; k < truth.size(); ++k) {
      const TrackStep& s = steps[k];
      if (!s.has_state) continue;
      if (s.nis_dof > 0) {
        c.nis_sum += s.nis;
        c.dof_sum += s.nis_dof;
      }
      const TrackState& x = smooth ? *smoothed[k] : s.state;
      const auto e = PoseError(truth[k], x);
      c.position_sq_mm2 += e.tail<3>().squaredNorm();
      ++c.states;
      for (int i = 0; i < 6; ++i) {
        c.inside += std::abs(e[i]) <= std::sqrt(x.StatedCovariance()(i, i));
        ++c.components;
      }
    }
  }
  return c;
}

// Both models, each on its own motion (Singer's: its accelerations of the
// defaults, 0.05 m/s^2 and 1 deg/s^2 over 1.5 s, on the white part).
TEST(Tracker, NisAndErrorsAreWhatTheFilterStatesOnItsOwnMotionModel) {
  const TrackerOptions defaults;
  const track_sim::Manoeuvre singer{defaults.manoeuvre_accel_m_s2,
                                    defaults.manoeuvre_angular_accel_deg_s2,
                                    defaults.manoeuvre_time_s};
  for (const MotionModel model : {MotionModel::kConstantVelocity, MotionModel::kSinger}) {
    const Consistency c =
        RunModelMotion(20, 150, 0.5, false, PoolCamera(), 0.0, model,
                       model == MotionModel::kSinger ? singer : track_sim::Manoeuvre{});
    // The sum of NIS is chi-square with the summed dof: its 95 % band.
    const double mean = c.nis_sum / c.dof_sum;
    const double band = 1.96 * std::sqrt(2.0 / c.dof_sum);
    std::printf(
        "%s: mean NIS / dof %.4f (95 %% band 1 +- %.4f over %.0f dof); %.1f %% of "
        "errors within 1 sigma\n",
        MotionModelName(model), mean, band, c.dof_sum, 100.0 * c.inside / c.components);
    EXPECT_NEAR(mean, 1.0, band) << MotionModelName(model);
    EXPECT_NEAR(static_cast<double>(c.inside) / c.components, 0.683, 0.05)
        << MotionModelName(model);
  }
}

// A vehicle that sways and turns over seconds (Singer's accelerations of
// 0.3 m/s^2 and 6 deg/s^2 over 2 s, on the same white part): the
// constant-velocity filter, told only of the white part, reads the
// accelerations as surprises (NIS above its band), Singer's model told of
// them is honest.
TEST(Tracker, SingersModelStatesWhatAConstantVelocityModelCannot) {
  const track_sim::Manoeuvre manoeuvre{0.3, 6.0, 2.0};
  const Consistency cv = RunModelMotion(10, 150, 0.5, false, PoolCamera(), 0.0,
                                        MotionModel::kConstantVelocity, manoeuvre);
  const Consistency singer = RunModelMotion(10, 150, 0.5, false, PoolCamera(), 0.0,
                                            MotionModel::kSinger, manoeuvre);
  const double band = 1.96 * std::sqrt(2.0 / singer.dof_sum);
  std::printf(
      "manoeuvring: NIS / dof constant velocity %.4f, Singer %.4f (band 1 +- %.4f); "
      "within 1 sigma %.1f %%, %.1f %%; position RMS %.1f, %.1f mm\n",
      cv.nis_sum / cv.dof_sum, singer.nis_sum / singer.dof_sum, band,
      100.0 * cv.inside / cv.components, 100.0 * singer.inside / singer.components,
      cv.position_rms_mm(), singer.position_rms_mm());
  EXPECT_GT(cv.nis_sum / cv.dof_sum, 1.0 + 2.0 * band);
  EXPECT_NEAR(singer.nis_sum / singer.dof_sum, 1.0, band);
  EXPECT_NEAR(static_cast<double>(singer.inside) / singer.components, 0.683, 0.05);
}

// A layout known to centimetres (a drawing) moves each light's pixel by the
// same error frame after frame: as white noise the filter's covariance
// averages it down (measured with 40 mm: 14 % of the errors within 1 sigma,
// NIS / dof 0.58). The consider analysis (tracker.h) states it: within the
// linear regime (10 mm at 6 m) the errors are what the tracker states, the
// filter's and the smoother's; with 40 mm the ring's weakly seen tilt is
// no longer linear in the offsets and the stated sigma covers less
// (docs/tracking.md, "The layout's error").
TEST(Tracker, ALayoutKnownToCentimetresIsAnErrorTheTrackerStates) {
  for (const double layout_mm : {10.0, 40.0}) {
    for (const bool smooth : {false, true}) {
      const Consistency c =
          RunModelMotion(smooth ? 10 : 40, 150, 0.5, smooth, PoolCamera(), layout_mm);
      const double mean = c.nis_sum / c.dof_sum;
      const double band = 1.96 * std::sqrt(2.0 / c.dof_sum);
      const double inside = static_cast<double>(c.inside) / c.components;
      std::printf(
          "layout %.0f mm off, %s: mean NIS / dof %.4f (95 %% band 1 +- %.4f over %.0f "
          "dof); %.1f %% of errors within 1 sigma\n",
          layout_mm, smooth ? "smoother" : "filter", mean, band, c.dof_sum,
          100.0 * inside);
      // A run's offsets are one draw for all its frames, so the NIS of
      // one seed strays beyond the band of independent frames: over five
      // seeds 0.95-1.08 (10 mm) and 0.89-1.03 (40 mm); within 1 sigma
      // 65-70 % (10 mm, the smoother 64-76 %) and 50-58 % (40 mm).
      EXPECT_NEAR(mean, 1.0, layout_mm == 10.0 ? 0.1 : 0.15);
      if (layout_mm == 10.0)
        EXPECT_NEAR(inside, 0.683, smooth ? 0.08 : 0.05);
      else
        EXPECT_GT(inside, 0.45);
    }
  }
}

TEST(Tracker, SmootherIsConsistentAndBetterThanTheFilter) {
  const Consistency filtered = RunModelMotion(6, 150, 0.5, false, PoolCamera());
  const Consistency smoothed = RunModelMotion(6, 150, 0.5, true, PoolCamera());
  std::printf(
      "within 1 sigma: filter %.1f %%, smoother %.1f %%; position RMS filter %.1f mm, "
      "smoother %.1f mm\n",
      100.0 * filtered.inside / filtered.components,
      100.0 * smoothed.inside / smoothed.components, filtered.position_rms_mm(),
      smoothed.position_rms_mm());
  EXPECT_LT(smoothed.position_rms_mm(), 0.95 * filtered.position_rms_mm());
  EXPECT_NEAR(static_cast<double>(smoothed.inside) / smoothed.components, 0.683, 0.05);
}

struct ApproachRun {
  double filter_position_sq = 0.0, frame_position_sq = 0.0;
  double filter_rotation_sq = 0.0, frame_rotation_sq = 0.0;
  int both = 0;
  int frames_with_2_lights = 0, estimates_with_2_lights = 0;
  int frames_with_1_3_lights = 0, estimates_with_1_3_lights = 0;
  int lost = 0, coasting = 0, swaps = 0;
  double nis = 0.0, dof = 0.0;
};

// The constant-velocity model's noise for the approach: about its
// oscillation's.
TrackerOptions ApproachOptions() {
  TrackerOptions options;
  options.accel_noise_m_s2 = 0.03;
  options.angular_accel_noise_deg_s2 = 1.0;
  return options;
}

// The approach from 15 m to 0.4 m; the per-frame pose where it has >= 4
// lights; the filter started by the per-frame pose.
void RunApproachOnce(const CameraModel& camera, bool ids_given, std::mt19937_64& rng,
                     const TrackerOptions& options, ApproachRun* out) {
  const Layout layout = PoolLayout();
  auto tracker = MakeTracker(options, camera);
  const auto truth = track_sim::Approach(30.0, 15.0, 0.4, 0.5);
  ApproachRun& run = *out;
  bool started = false;
  for (const TruthFrame& t : truth) {
    TrackFrame f = track_sim::Observe(camera, layout, t, 0.5, rng, true);
    std::vector<Eigen::Vector3d> points;
    std::vector<Eigen::Vector2d> pixels;
    for (const TrackBlob& b : f.blobs) {
      points.push_back(
          layout.landmarks[layout.IndexOf(b.light_id)].position_in_station_mm);
      pixels.push_back(b.pixel_px);
    }
    std::optional<PoseEstimate> per_frame;
    if (points.size() >= 4) {
      PoseEstimatorOptions po;
      po.pixel_sigma_px = 0.5;
      per_frame = EstimatePose(camera, points, pixels, po);
      // Unambiguous as the pipeline's matcher says it (match.h's
      // ambiguity_chi2): at 15 m the planar ring's mirrored pose is often
      // as good.
      const auto& c = per_frame->candidates;
      const bool unambiguous =
          c.size() == 1 || (c.size() > 1 && 2.0 * (c[1].cost - c[0].cost) / 0.25 >= 9.0);
      if (per_frame->ok() && unambiguous) {
        f.start_pose = per_frame->best().cam_from_station;
        f.start_covariance = per_frame->covariance.covariance;
      }
    }
    f.ids_given = ids_given;
    if (!ids_given) {
      for (TrackBlob& b : f.blobs) b.light_id = tracker.tracking() ? -1 : b.light_id;
    }
    const std::size_t n_lights = f.blobs.size();
    const TrackStep s = tracker.Step(f);
    started = started || s.status == TrackStatus::kStarted;
    run.lost += s.status == TrackStatus::kLost;
    run.nis += s.nis;
    run.dof += s.nis_dof;
    run.coasting += s.status == TrackStatus::kCoasting;
    for (const LightUse& use : s.lights) {
      // The blobs were made in layout order: blob i is the i-th light in view.
      int k = 0, expected = -1;
      for (const Landmark& l : layout.landmarks) {
        const auto px = Project(camera, t.CamFromStation() * l.position_in_station_mm);
        if (px && camera.InImage(*px) && k++ == use.blob) expected = l.id;
      }
      run.swaps += use.used && use.light_id != expected;
    }
    if (n_lights >= 2 && started) {
      ++run.frames_with_2_lights;
      run.estimates_with_2_lights += s.has_state;
    }
    if (n_lights >= 1 && n_lights <= 3) {
      ++run.frames_with_1_3_lights;
      run.estimates_with_1_3_lights += s.has_state;
    }
    if (s.has_state && per_frame && per_frame->ok()) {
      const auto ef = PoseError(t, s.state);
      TrackState frame_state;
      const Rigid3d& p = per_frame->best().cam_from_station;
      frame_state.R_station_cam = p.rotation.transpose();
      frame_state.p_station_cam_mm = -frame_state.R_station_cam * p.translation;
      const auto ep = PoseError(t, frame_state);
      run.filter_position_sq += ef.tail<3>().squaredNorm();
      run.frame_position_sq += ep.tail<3>().squaredNorm();
      run.filter_rotation_sq += ef.head<3>().squaredNorm();
      run.frame_rotation_sq += ep.head<3>().squaredNorm();
      ++run.both;
    }
  }
}

// Three approaches, each its own noise.
ApproachRun RunApproach(const CameraModel& camera, bool ids_given,
                        const TrackerOptions& options = ApproachOptions()) {
  auto rng = test_random::TestRng();
  ApproachRun run;
  for (int i = 0; i < 3; ++i) RunApproachOnce(camera, ids_given, rng, options, &run);
  return run;
}

void ExpectApproachTargets(const ApproachRun& run) {
  const double pos_ratio = std::sqrt(run.filter_position_sq / run.frame_position_sq);
  const double rot_ratio = std::sqrt(run.filter_rotation_sq / run.frame_rotation_sq);
  std::printf(
      "over %d frames with both: filter / per-frame RMS position %.3f, rotation %.3f; "
      "estimates in %d of %d frames with >= 2 lights, %d of %d with 1-3; "
      "coasting %d, lost %d; NIS / dof %.3f\n",
      run.both, pos_ratio, rot_ratio, run.estimates_with_2_lights,
      run.frames_with_2_lights, run.estimates_with_1_3_lights, run.frames_with_1_3_lights,
      run.coasting, run.lost, run.nis / run.dof);
  EXPECT_GT(run.both, 2000);
  EXPECT_LE(pos_ratio, 0.5);
  EXPECT_LE(rot_ratio, 0.5);
  EXPECT_EQ(run.estimates_with_2_lights, run.frames_with_2_lights);
  EXPECT_GT(run.frames_with_1_3_lights, 5);
  EXPECT_EQ(run.swaps, 0);
}

TEST(Tracker, DockingApproachBeatsThePerFramePoseAndKeepsGoingWithFewLights) {
  ExpectApproachTargets(RunApproach(PoolCamera(), true));
}

// Singer's model with its default accelerations (about the approach's
// oscillation) and a small white part meets the same targets, the lights
// named by the prediction. (Not always nearer the truth here than the
// constant-velocity model at 0.03 m/s^2: on one set of draws 0.318 of the
// per-frame error against its 0.314. At 0.5 px the white part both need is
// small; on the renders' finer centres, against the constant-velocity
// model matched at 0.15 m/s^2, it is nearer: docs/tracking-renders.md.)
TEST(Tracker, SingersModelOnTheDockingApproachMeetsTheTargets) {
  TrackerOptions singer;
  singer.motion_model = MotionModel::kSinger;
  singer.accel_noise_m_s2 = 0.01;
  singer.angular_accel_noise_deg_s2 = 0.3;
  ExpectApproachTargets(RunApproach(PoolCamera(), false, singer));
}

TEST(Tracker, AssociationByPredictionNamesTheLightsWithoutIds) {
  ExpectApproachTargets(RunApproach(PoolCamera(), false));
}

TEST(Tracker, ThroughADomePort) {
  CameraModel camera = MakePinholeCamera(700.0, 720, 576);
  DomePort dome;
  dome.inner_radius_mm = 50.0;
  dome.outer_radius_mm = 56.0;
  dome.camera_offset_mm = Eigen::Vector3d(0.0, 0.0, 3.0);
  camera.dome_port = dome;
  ExpectApproachTargets(RunApproach(camera, false));
}

}  // namespace
}  // namespace dockbench::track

// The tracker's behaviour on short runs with truth: the gate, the
// association by prediction, bad times, coasting, loss and restart, one
// light, bad options, the smoother over a file.
#include "dockbench/track/tracker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dockbench/track/history.h"
#include "dockbench/track/smoother.h"
#include "test_random.h"
#include "tracker_common.h"

namespace dockbench::track {
namespace {

using test_common::MakeTracker;
using test_common::PoolCamera;
using test_common::PoolLayout;
using test_common::PoseError;
using track_sim::TruthFrame;

// A steady approach at 6 m, identified lights, the tracker started on the
// first frame.
struct Steady {
  CameraModel camera = PoolCamera();
  Layout layout = PoolLayout();
  std::vector<TruthFrame> truth = track_sim::Approach(30.0, 6.0, 4.0, 0.5);
  std::mt19937_64 rng = test_random::TestRng();
  Tracker tracker = MakeTracker(TrackerOptions{});
  TrackFrame Frame(std::size_t k) {
    TrackFrame f = track_sim::Observe(camera, layout, truth[k], 0.5, rng, true);
    if (k == 0) f.start_pose = truth[0].CamFromStation();
    return f;
  }
};

TEST(Tracker, AnOutlierFailsTheGateAndIsNamedNotAveragedIn) {
  Steady s;
  for (std::size_t k = 0; k < 30; ++k) s.tracker.Step(s.Frame(k));
  TrackFrame f = s.Frame(30);
  ASSERT_GE(f.blobs.size(), 5u);
  const int outlier_id = f.blobs[2].light_id;
  // The same frame without the outlier's light, through a copy.
  Tracker copy = s.tracker;
  TrackFrame without = f;
  without.blobs.erase(without.blobs.begin() + 2);
  const TrackStep clean = copy.Step(without);
  f.blobs[2].pixel_px += Eigen::Vector2d(25.0, -10.0);
  const TrackStep step = s.tracker.Step(f);
  ASSERT_EQ(step.status, TrackStatus::kTracking);
  int used = 0;
  for (const LightUse& u : step.lights) {
    used += u.used;
    if (u.light_id == outlier_id) {
      EXPECT_FALSE(u.used);
      EXPECT_GT(u.mahalanobis_sq, 13.8);
    }
  }
  EXPECT_EQ(used, static_cast<int>(f.blobs.size()) - 1);
  EXPECT_EQ(step.nis_dof, 2 * used);
  EXPECT_LT((step.state.p_station_cam_mm - clean.state.p_station_cam_mm).norm(), 1e-6);
}

TEST(Tracker, UnidentifiedBlobsInAnyOrderGetTheirLightsFromThePrediction) {
  Steady s;
  for (std::size_t k = 0; k < 30; ++k) s.tracker.Step(s.Frame(k));
  TrackFrame f = s.Frame(30);
  std::vector<int> truth_ids;
  for (TrackBlob& b : f.blobs) truth_ids.push_back(b.light_id);
  std::reverse(f.blobs.begin(), f.blobs.end());
  std::reverse(truth_ids.begin(), truth_ids.end());
  for (TrackBlob& b : f.blobs) b.light_id = -1;
  f.ids_given = false;
  const TrackStep step = s.tracker.Step(f);
  ASSERT_EQ(step.lights.size(), f.blobs.size());
  for (const LightUse& u : step.lights) {
    EXPECT_TRUE(u.used);
    EXPECT_EQ(u.light_id, truth_ids[u.blob]);
  }
}

TEST(Tracker, TimeThatDoesNotAdvanceSkipsTheFrameAndKeepsTheTrack) {
  Steady s;
  for (std::size_t k = 0; k < 10; ++k) s.tracker.Step(s.Frame(k));
  const TrackState before = *s.tracker.state();
  for (double t : {s.truth[9].time_s, s.truth[5].time_s, std::nan(""), HUGE_VAL}) {
    TrackFrame f = s.Frame(10);
    f.time_s = t;
    const TrackStep step = s.tracker.Step(f);
    EXPECT_EQ(step.status, TrackStatus::kInvalidTime) << t;
    EXPECT_NE(step.message.find("frame skipped, track kept"), std::string::npos)
        << step.message;
    EXPECT_TRUE(step.has_state);
    EXPECT_EQ(step.state.p_station_cam_mm, before.p_station_cam_mm);
  }
  EXPECT_EQ(s.tracker.Step(s.Frame(10)).status, TrackStatus::kTracking);
}

TEST(Tracker, WithoutLightsItCoastsWithGrowingUncertaintyThenIsLostThenRestarts) {
  Steady s;
  for (std::size_t k = 0; k < 30; ++k) s.tracker.Step(s.Frame(k));
  double last_sigma = 0.0;
  std::size_t k = 30;
  TrackStep step;
  for (; k < 70; ++k) {
    TrackFrame f = s.Frame(k);
    f.blobs.clear();
    step = s.tracker.Step(f);
    if (step.status == TrackStatus::kLost) break;
    ASSERT_EQ(step.status, TrackStatus::kCoasting) << k;
    const double sigma = std::sqrt(step.state.covariance.block<3, 3>(3, 3).trace());
    EXPECT_GT(sigma, last_sigma);
    last_sigma = sigma;
  }
  // Lost once more than max_coast_s (1 s) went by without a light.
  EXPECT_EQ(step.status, TrackStatus::kLost);
  EXPECT_GT(step.since_update_s, 1.0);
  EXPECT_LT(step.since_update_s, 1.0 + 2.0 / 30.0);
  EXPECT_FALSE(step.has_state);
  // No start pose: initialising; with one: started.
  EXPECT_EQ(s.tracker.Step(s.Frame(++k)).status, TrackStatus::kInitialising);
  TrackFrame f = s.Frame(++k);
  f.start_pose = s.truth[k].CamFromStation();
  EXPECT_EQ(s.tracker.Step(f).status, TrackStatus::kStarted);
}

TEST(Tracker, OneLightStillCorrectsTheState) {
  Steady s;
  for (std::size_t k = 0; k < 30; ++k) s.tracker.Step(s.Frame(k));
  double coasted = 0.0, corrected = 0.0;
  {
    Tracker copy = s.tracker;
    for (std::size_t k = 30; k < 45; ++k) {
      TrackFrame f = s.Frame(k);
      f.blobs.clear();
      coasted = std::sqrt(copy.Step(f).state.covariance.block<3, 3>(3, 3).trace());
    }
  }
  for (std::size_t k = 30; k < 45; ++k) {
    TrackFrame f = s.Frame(k);
    f.blobs.resize(1);
    const TrackStep step = s.tracker.Step(f);
    ASSERT_EQ(step.status, TrackStatus::kTracking);
    corrected = std::sqrt(step.state.covariance.block<3, 3>(3, 3).trace());
  }
  EXPECT_LT(corrected, coasted);
}

TEST(Tracker, OptionsOutOfRangeAreRefusedByName) {
  struct Case {
    void (*set)(TrackerOptions*);
    const char* field;
  };
  const Case cases[] = {
      {[](TrackerOptions* o) { o->accel_noise_m_s2 = 0.0; }, "accel_noise_m_s2"},
      {[](TrackerOptions* o) { o->accel_noise_m_s2 = -1.0; }, "accel_noise_m_s2"},
      {[](TrackerOptions* o) { o->accel_noise_m_s2 = std::nan(""); }, "accel_noise_m_s2"},
      {[](TrackerOptions* o) { o->angular_accel_noise_deg_s2 = HUGE_VAL; },
       "angular_accel_noise_deg_s2"},
      {[](TrackerOptions* o) { o->manoeuvre_time_s = 1e-300; }, "manoeuvre_time_s"},
      {[](TrackerOptions* o) { o->manoeuvre_accel_m_s2 = -0.1; }, "manoeuvre_accel_m_s2"},
      {[](TrackerOptions* o) { o->motion_model = static_cast<MotionModel>(7); },
       "motion_model"},
      {[](TrackerOptions* o) { o->gate_probability = 1.0; }, "gate_probability"},
      {[](TrackerOptions* o) { o->max_coast_s = 0.0; }, "max_coast_s"},
      {[](TrackerOptions* o) { o->max_iterations = 0; }, "max_iterations"},
      // The range of --centroid-sigma-floor, [0, 100).
      {[](TrackerOptions* o) { o->sigma_floor_px = 100.0; }, "sigma_floor_px"},
      {[](TrackerOptions* o) { o->sigma_floor_px = -0.1; }, "sigma_floor_px"},
  };
  for (const Case& c : cases) {
    TrackerOptions o;
    c.set(&o);
    std::string error;
    EXPECT_FALSE(Tracker::Create(PoolCamera(), PoolLayout(), o, &error));
    EXPECT_NE(error.find(c.field), std::string::npos) << error;
  }
}

// The smoother over a history file gives what it gives over the records in
// memory, through a loss and a restart (two tracks, each smoothed alone).
// With the layout known to centimetres, the smoothed states' stated
// covariance (the update's share of the layout's error, history.h) too; and
// with Singer's model's 18 states.
void SmoothOverAFileAndInMemory(double layout_sigma_mm, MotionModel model) {
  const CameraModel camera = PoolCamera();
  const Layout layout = PoolLayout();
  auto rng = test_random::TestRng();
  const auto truth = track_sim::Approach(30.0, 6.0, 4.0, 0.5);
  TrackerOptions options;
  options.layout_sigma_mm = layout_sigma_mm;
  options.motion_model = model;
  Tracker tracker = MakeTracker(options);
  std::string error;
  auto file = TrackHistory::Open(StateSize(model), &error);
  ASSERT_TRUE(file) << error;
  tracker.KeepHistory(true);
  tracker.RecordTo(&*file);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    TrackFrame f = track_sim::Observe(camera, layout, truth[k], 0.5, rng, true);
    if (k == 0 || k == 80) f.start_pose = truth[k].CamFromStation();
    if (k >= 30 && k < 70) f.blobs.clear();  // lost after 1 s, then initialising
    tracker.Step(f);
  }
  ASSERT_TRUE(tracker.history_ok());
  ASSERT_EQ(file->size(), truth.size());
  const auto in_memory = Smooth(tracker.history());
  std::size_t visited = 0, states = 0;
  ASSERT_TRUE(SmoothHistory(
      *file,
      [&](std::size_t k, const std::optional<TrackState>& s) {
        EXPECT_EQ(k, visited++);
        ASSERT_EQ(s.has_value(), in_memory[k].has_value()) << k;
        if (!s) return;
        ++states;
        EXPECT_EQ(s->p_station_cam_mm, in_memory[k]->p_station_cam_mm) << k;
        EXPECT_EQ(s->a_cam_mm_s2, in_memory[k]->a_cam_mm_s2) << k;
        EXPECT_EQ(s->size(), StateSize(model)) << k;
        EXPECT_EQ(s->covariance, in_memory[k]->covariance) << k;
        EXPECT_EQ(s->StatedCovariance(), in_memory[k]->StatedCovariance()) << k;
        // The layout's share is stated on top of the smoother's own.
        const double share =
            (s->StatedCovariance() - s->covariance).diagonal().head<6>().minCoeff();
        if (layout_sigma_mm > 0.0)
          EXPECT_GT(share, 0.0) << k;
        else
          EXPECT_EQ(share, 0.0) << k;
      },
      &error))
      << error;
  EXPECT_EQ(visited, truth.size());
  EXPECT_GT(states, 60u);
  EXPECT_LT(states, truth.size());
}

TEST(Tracker, TheSmootherOverAFileIsTheSmootherInMemory) {
  for (const MotionModel model : {MotionModel::kConstantVelocity, MotionModel::kSinger})
    for (const double layout_sigma_mm : {0.0, 30.0}) {
      SCOPED_TRACE(std::string(MotionModelName(model)) + " " +
                   std::to_string(layout_sigma_mm));
      SmoothOverAFileAndInMemory(layout_sigma_mm, model);
    }
}

// An ambiguous first frame: the station's pose and the same station turned a
// quarter about its axis (the 4-fold ring's relabeling, the same pixels),
// the wrong one listed first, the blobs unnamed. The attitude prior (roll
// near 0) prefers the right one by (90/20)^2 = 20 per frame: the next frame
// decides, and the track is the right one's. Without the prior nothing can
// tell them apart: the hypotheses are dropped after max_deciding_s, and an
// unambiguous frame then starts the track.
TEST(Tracker, AnAmbiguousStartIsDecidedByTheFramesThatFollowOrDropped) {
  const CameraModel camera = PoolCamera();
  const Layout layout = PoolLayout();
  const std::vector<TruthFrame> truth = track_sim::Approach(30.0, 6.0, 4.0, 0.5);
  auto ambiguous = [&](std::size_t k, std::mt19937_64& rng) {
    TrackFrame f = track_sim::Observe(camera, layout, truth[k], 0.5, rng, false);
    Rigid3d turned = truth[k].CamFromStation();
    turned.rotation =
        turned.rotation * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
    f.start_alternatives = {turned, truth[k].CamFromStation()};
    return f;
  };
  {
    std::mt19937_64 rng = test_random::TestRng();
    TrackerOptions options;
    options.attitude_prior = AttitudePrior{0.0, 0.0, 20.0};
    Tracker tracker = MakeTracker(options);
    const TrackStep first = tracker.Step(ambiguous(0, rng));
    EXPECT_EQ(first.status, TrackStatus::kInitialising);
    EXPECT_FALSE(first.has_state);
    EXPECT_NE(first.message.find("deciding between 2 start poses"), std::string::npos)
        << first.message;
    const TrackStep second =
        tracker.Step(track_sim::Observe(camera, layout, truth[1], 0.5, rng, false));
    ASSERT_EQ(second.status, TrackStatus::kStarted) << second.message;
    EXPECT_NE(second.message.find("decided between 2 start poses"), std::string::npos)
        << second.message;
    for (std::size_t k = 2; k < 30; ++k) {
      const TrackStep step =
          tracker.Step(track_sim::Observe(camera, layout, truth[k], 0.5, rng, false));
      ASSERT_EQ(step.status, TrackStatus::kTracking) << k;
      const Eigen::Matrix<double, 6, 1> e = PoseError(truth[k], step.state);
      EXPECT_LT(e.head<3>().norm(), 2.0 * M_PI / 180.0) << k;  // not a quarter turn off
      EXPECT_LT(e.tail<3>().norm(), 100.0) << k;
    }
  }
  {
    std::mt19937_64 rng = test_random::TestRng();
    Tracker tracker = MakeTracker(TrackerOptions{});
    tracker.Step(ambiguous(0, rng));
    TrackStep step;
    std::size_t k = 1;
    for (; k < truth.size() && truth[k].time_s <= 2.0 + 1e-9; ++k) {
      step = tracker.Step(track_sim::Observe(camera, layout, truth[k], 0.5, rng, false));
      ASSERT_EQ(step.status, TrackStatus::kInitialising) << k << ": " << step.message;
      EXPECT_FALSE(step.has_state);
    }
    step = tracker.Step(track_sim::Observe(camera, layout, truth[k], 0.5, rng, false));
    EXPECT_EQ(step.status, TrackStatus::kInitialising);
    EXPECT_NE(step.message.find("did not decide between 2 start poses"),
              std::string::npos)
        << step.message;
    TrackFrame unambiguous =
        track_sim::Observe(camera, layout, truth[k + 1], 0.5, rng, false);
    unambiguous.start_pose = truth[k + 1].CamFromStation();
    EXPECT_EQ(tracker.Step(unambiguous).status, TrackStatus::kStarted);
  }
  {
    // Labelled pixels keep their ids: the turned pose's start is pulled onto
    // the lights the ids name, the right one's state, and the track starts
    // within a few frames on the right pose.
    std::mt19937_64 rng = test_random::TestRng();
    Tracker tracker = MakeTracker(TrackerOptions{});
    TrackFrame labelled = track_sim::Observe(camera, layout, truth[0], 0.5, rng, true);
    labelled.start_alternatives = ambiguous(0, rng).start_alternatives;
    TrackStep step = tracker.Step(labelled);
    std::size_t k = 0;
    while (step.status == TrackStatus::kInitialising && ++k < 10)
      step = tracker.Step(track_sim::Observe(camera, layout, truth[k], 0.5, rng, true));
    ASSERT_EQ(step.status, TrackStatus::kStarted) << step.message;
    EXPECT_LT(PoseError(truth[k], step.state).head<3>().norm(), 5.0 * M_PI / 180.0);
  }
}

}  // namespace
}  // namespace dockbench::track

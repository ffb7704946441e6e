// `pose --filter` as library calls (pose_filter.h): the options, the filter
// over rendered camera frames of an approach with truth, and over labelled
// pixels, with their JSON and CSV.
#include "dockbench/workflow/pose_filter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dockbench/render/render.h"
#include "dockbench/workflow/pose_frames.h"
#include "dockbench/workflow/pose_pixels.h"
#include "fixtures.h"
#include "test_random.h"
#include "track_sim.h"

namespace dockbench::workflow {
namespace {

using test_fixtures::FixtureCamera;
using test_fixtures::FixtureLayout;

std::size_t CsvFields(const std::string& line) {
  return static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
}

PoseOptions FilterOptions() {
  PoseOptions o;
  o.filter = true;
  o.fps = 30.0;
  o.accel_noise_m_s2 = 0.1;
  o.angular_accel_noise_deg_s2 = 3.0;
  o.given = {"--filter", "--fps", "--accel-noise", "--angular-accel-noise"};
  return o;
}

TEST(PoseFilter, OptionsAreRefusedByTheirFlagOrKeyword) {
  auto refused = [](PoseOptions o, PoseScope run, bool by_keyword) {
    std::string error;
    EXPECT_FALSE(o.Validate(run, by_keyword, &error));
    return error;
  };
  PoseOptions o = FilterOptions();
  o.fps = 0.0;
  EXPECT_EQ(refused(o, kCameraFrames, false),
            "--fps: must be in (0, 1e6] frames a second");
  PoseOptions pixels = o;
  pixels.pixel_sigma_px = 0.5;
  EXPECT_EQ(refused(pixels, kLabelledPixels, true).rfind("fps: must be", 0), 0u);
  // Not given: image files have no times of their own, a pixels file may.
  o.given.erase("--fps");
  std::string error;
  EXPECT_TRUE(o.Validate(kCameraFrames, false, &error)) << error;
  EXPECT_FALSE(FramePoser::Create(FixtureCamera(), FixtureLayout("ring8_distinguished"),
                                  o, &error));
  EXPECT_EQ(
      error,
      "--filter needs --fps (the frames' rate) or --times FILE: image files carry no "
      "times");
  o.pixel_sigma_px = 0.5;
  auto filter = PoseFilter::Create(FixtureCamera(), FixtureLayout("ring8_distinguished"),
                                   o, 1, &error, 0.0, true);
  ASSERT_TRUE(filter) << error;
  io::FrameObservation untimed{"f7", {0}, {{1.0, 2.0}}, std::nullopt};
  EXPECT_FALSE(filter->Step(untimed, io::PoseRecord{}, &error));
  EXPECT_EQ(error,
            "frame 'f7' has no time_s: give --fps (the frames' rate) or a time_s column");
  io::FrameObservation timed = untimed;
  timed.time_s = 2.5;
  const auto step = filter->Step(timed, io::PoseRecord{}, &error);
  ASSERT_TRUE(step) << error;
  EXPECT_EQ(step->status, track::TrackStatus::kInitialising);
  o = PoseOptions{};
  o.fps = 30.0;
  o.given = {"--fps"};
  EXPECT_NE(refused(o, kCameraFrames, false).find("--fps: apply with --filter"),
            std::string::npos);
  o = FilterOptions();
  EXPECT_NE(refused(o, kLabelledPixels, false).find("needs --pixel-sigma"),
            std::string::npos);
  for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    o = FilterOptions();
    o.accel_noise_m_s2 = bad;
    EXPECT_FALSE(TrackerOptionsOf(o, false, &error));
    EXPECT_EQ(error.rfind("--accel-noise: must be", 0), 0u) << error;
    o = FilterOptions();
    o.max_coast_s = bad;
    EXPECT_FALSE(TrackerOptionsOf(o, true, &error));
    EXPECT_EQ(error.rfind("max_coast_s: must be", 0), 0u) << error;
  }
}

// Singer's model's options reach the tracker; its parameters with the
// constant-velocity model would not act and are refused, as are values out
// of range, by flag or keyword; without --filter, --motion-model is refused.
TEST(PoseFilter, SingersOptionsReachTheTrackerOrAreRefused) {
  std::string error;
  PoseOptions o = FilterOptions();
  o.motion_model = track::MotionModel::kSinger;
  o.manoeuvre_accel_m_s2 = 0.2;
  o.manoeuvre_angular_accel_deg_s2 = 4.0;
  o.manoeuvre_time_s = 3.0;
  o.given.insert({"--motion-model", "--manoeuvre-accel", "--manoeuvre-angular-accel",
                  "--manoeuvre-time"});
  auto t = TrackerOptionsOf(o, false, &error);
  ASSERT_TRUE(t) << error;
  EXPECT_EQ(t->motion_model, track::MotionModel::kSinger);
  EXPECT_EQ(t->manoeuvre_accel_m_s2, 0.2);
  EXPECT_EQ(t->manoeuvre_angular_accel_deg_s2, 4.0);
  EXPECT_EQ(t->manoeuvre_time_s, 3.0);
  PoseOptions cv = o;
  cv.motion_model = track::MotionModel::kConstantVelocity;
  EXPECT_FALSE(TrackerOptionsOf(cv, false, &error));
  EXPECT_EQ(error,
            "--manoeuvre-accel, --manoeuvre-angular-accel, --manoeuvre-time: apply with "
            "--motion-model singer");
  EXPECT_FALSE(TrackerOptionsOf(cv, true, &error));
  EXPECT_EQ(error.rfind("manoeuvre_accel_m_s2", 0), 0u) << error;
  for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL, 1e-300}) {
    PoseOptions b = o;
    b.manoeuvre_time_s = bad;
    EXPECT_FALSE(TrackerOptionsOf(b, false, &error));
    EXPECT_EQ(error.rfind("--manoeuvre-time: must be", 0), 0u) << error;
    if (bad == 1e-300) continue;  // a tiny acceleration is a valid one
    b = o;
    b.manoeuvre_accel_m_s2 = bad;
    EXPECT_FALSE(TrackerOptionsOf(b, true, &error));
    EXPECT_EQ(error.rfind("manoeuvre_accel_m_s2: must be", 0), 0u) << error;
  }
  PoseOptions unfiltered;
  unfiltered.motion_model = track::MotionModel::kSinger;
  unfiltered.given = {"--motion-model"};
  EXPECT_FALSE(unfiltered.Validate(kCameraFrames, false, &error));
  EXPECT_EQ(error, "--motion-model: apply with --filter");
}

// One floor for a centre's sigma: given, the blobs carry it and the filter
// adds none of its own; not given, the filter keeps its 0.25 px.
TEST(PoseFilter, TheCentroidSigmaFloorWhenGivenIsTheFiltersToo) {
  std::string error;
  PoseOptions o = FilterOptions();
  auto t = TrackerOptionsOf(o, false, &error);
  ASSERT_TRUE(t) << error;
  EXPECT_EQ(t->sigma_floor_px, track::TrackerOptions{}.sigma_floor_px);
  o.centroid_sigma_floor_px = 0.05;
  o.given.insert("--centroid-sigma-floor");
  t = TrackerOptionsOf(o, false, &error);
  ASSERT_TRUE(t) << error;
  EXPECT_EQ(t->sigma_floor_px, 0.05);
}

// Rendered frames of an approach from 8 m to 2 m through the frame poser:
// the filter has a state in every frame after its start, names the lights
// as the renderer placed them, and its error is within what it states. (Not
// nearer the truth than the per-frame pose here: a clean render's centres
// are good to a few hundredths of a pixel, below the filter's 0.25 px floor
// for real blobs, so the per-frame pose is the better one on them.)
TEST(PoseFilter, RenderedApproachThroughTheFramePoser) {
  const CameraModel camera = FixtureCamera();
  // Distinguished: a symmetric ring without a cue would never start.
  const Layout layout = FixtureLayout("ring8_distinguished");
  std::string error;
  // 10 frames a second: a render costs a tenth of a second.
  PoseOptions options = FilterOptions();
  options.fps = 10.0;
  auto poser = FramePoser::Create(camera, layout, options, &error);
  ASSERT_TRUE(poser) << error;
  const auto truth = track_sim::Approach(options.fps, 8.0, 2.0, 1.5);
  double filter_sq = 0.0, frame_sq = 0.0;
  int both = 0, started = 0, with_state = 0, swaps = 0, within_3_sigma = 0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const Rigid3d pose = truth[k].CamFromStation();
    const render::RenderedFrame f =
        render::RenderStation(camera, layout, pose, render::RenderOptions{});
    const FramePose p = poser->Process("f" + std::to_string(k), f.image);
    ASSERT_TRUE(p.filter);
    const track::TrackStep& s = *p.filter;
    started += s.status == track::TrackStatus::kStarted;
    if (started == 0) continue;
    with_state += s.has_state;
    for (const track::LightUse& u : s.lights) {
      const int l = layout.IndexOf(u.light_id);
      swaps += u.used && (f.lights[l].pixel - u.pixel_px).norm() > 3.0;
    }
    if (s.has_state && p.ok()) {
      const Rigid3d& per_frame = p.lights.match.best.cam_from_station;
      const Eigen::Vector3d e = s.state.CamFromStation().translation - pose.translation;
      const Eigen::Matrix3d cov = s.state.CamFromStationCovariance().block<3, 3>(3, 3);
      within_3_sigma += e.dot(cov.ldlt().solve(e)) <= 14.2;  // chi-square 3 dof, 99.7 %
      filter_sq += e.squaredNorm();
      frame_sq += (per_frame.translation - pose.translation).squaredNorm();
      ++both;
    }
    // The JSON and CSV carry the filter.
    if (k % 10 == 0) {
      const auto j = FramePoseJson(p, layout, false, false);
      EXPECT_EQ(j["filter"]["status"], track::TrackStatusName(s.status));
      EXPECT_EQ(CsvFields(FramePoseCsvRow(p)), CsvFields(FramePoseCsvHeader(true)));
    }
  }
  std::printf(
      "%d frames, %d with a state after the start; filter RMS position %.2f mm, "
      "per-frame %.2f mm over %d frames, %d within the filter's 99.7 %% ellipsoid\n",
      static_cast<int>(truth.size()), with_state, std::sqrt(filter_sq / both),
      std::sqrt(frame_sq / both), both, within_3_sigma);
  EXPECT_EQ(started, 1);
  EXPECT_GT(both, 35);
  EXPECT_EQ(swaps, 0);
  EXPECT_GE(within_3_sigma, 0.95 * both);
}

// Labelled pixels of an approach: the filter's JSON and CSV per frame, and
// nearer the truth than the per-frame pose.
TEST(PoseFilter, LabelledPixelsOfAnApproach) {
  const CameraModel camera = FixtureCamera("donn_pool_720x576");
  const Layout layout = FixtureLayout("donn_pool_station_drawing");
  PoseOptions options = FilterOptions();
  options.pixel_sigma_px = 0.5;
  std::string error;
  auto filter = PoseFilter::Create(camera, layout, options, 1, &error, 0.0, true);
  ASSERT_TRUE(filter) << error;
  const PixelPoseOptions pixel = PixelPoseOptionsOf(options);
  auto rng = test_random::TestRng();
  const auto truth = track_sim::Approach(30.0, 10.0, 2.5, 0.5);
  double filter_sq = 0.0, frame_sq = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const track::TrackFrame t =
        track_sim::Observe(camera, layout, truth[k], 0.5, rng, true);
    io::FrameObservation frame;
    frame.frame_id = "f" + std::to_string(k);
    for (const track::TrackBlob& b : t.blobs) {
      frame.landmark_ids.push_back(b.light_id);
      frame.pixels_px.push_back(b.pixel_px);
    }
    const auto record =
        PosePixelFrame(camera, layout, frame, pixel, "sim", "drawing", &error);
    ASSERT_TRUE(record) << error;
    const auto step = filter->Step(frame, *record, &error);
    ASSERT_TRUE(step) << error;
    const track::TrackStep& s = *step;
    if (k == 0) continue;
    EXPECT_EQ(CsvFields(io::PoseCsvRow(*record) + FilterCsvColumns(s)),
              CsvFields(io::PoseCsvHeader()) + CsvFields(FilterCsvHeader()) - 1);
    ASSERT_TRUE(s.has_state) << k << " " << track::TrackStatusName(s.status);
    EXPECT_EQ(FilterJson(s)["nis_dof"], 2 * static_cast<int>(t.blobs.size()));
    const Rigid3d pose = truth[k].CamFromStation();
    filter_sq += (s.state.CamFromStation().translation - pose.translation).squaredNorm();
    frame_sq += (record->candidates[0].cam_from_station.translation - pose.translation)
                    .squaredNorm();
  }
  std::printf("filter / per-frame RMS position %.3f\n", std::sqrt(filter_sq / frame_sq));
  EXPECT_LT(filter_sq, 0.36 * frame_sq);
}

}  // namespace
}  // namespace dockbench::workflow

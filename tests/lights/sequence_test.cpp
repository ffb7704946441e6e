// Rendered approaches from 15 m to 1 m, with and without the reflection in
// the surface and noisy lamps: every frame where all lights are visible and
// separable gets the right assignment; the pose error is consistent with the
// reported covariance; frames that see too few lights say so.
#include <gtest/gtest.h>

#include <cstdio>

#include "dockbench/groundtest/robustness.h"
#include "dockbench/io/camera_io.h"
#include "dockbench/lights/frame.h"
#include "dockbench/render/render.h"
#include "fixtures.h"

namespace dockbench::lights {
namespace {

struct Totals {
  int all_visible = 0, correct_when_all_visible = 0, partial = 0, with_pose = 0;
  double nees_sum = 0.0;
  int nees_n = 0;
  int lamp_on_a_light = 0;
};

// A lamp within two of its and a light's radii (plus 2 px) of a light's
// centre shifts that light's centroid by up to a pixel through their halos,
// far beyond the centroid sigma the detector can know of: such frames are
// outside the covariance's model, so the NEES leaves them out, and their
// error is held to a bound of its own instead.
bool LampOnALight(const render::RenderedFrame& f) {
  for (const auto& lamp : f.lamps)
    for (const auto& l : f.lights)
      if (l.visible() &&
          (lamp.pixel - l.pixel).norm() < 2.0 * (lamp.radius_px + l.radius_px) + 2.0)
        return true;
  return false;
}

Totals RunApproach(const render::RenderOptions& base, bool track) {
  std::string error;
  const CameraModel camera = test_fixtures::FixtureCamera();
  const Layout layout = test_fixtures::FixtureLayout("ring8_distinguished");
  FramePipelineOptions o;
  o.track = track;
  auto pipeline = FramePipeline::Create(camera, layout, o, &error);
  EXPECT_TRUE(pipeline) << error;
  Totals t;
  const auto poses = groundtest::ApproachPoses(15000.0, 1000.0, 60);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    render::RenderOptions ro = base;
    ro.seed = 100 + i;
    const render::RenderedFrame f =
        render::RenderStation(camera, layout, poses[i], ro, &error);
    const FrameResult r = pipeline->Process(f.image);
    // "Visible" also asks for a light bright enough to stand out: 10 % of
    // full scale after the water (coastal water at 15 m leaves less).
    bool all_visible = true;
    for (const auto& l : f.lights)
      all_visible = all_visible && l.visible() && l.peak >= 0.1;
    const groundtest::FrameScore s = groundtest::ScoreFrame(f, poses[i], r);
    if (all_visible && render::LightsSeparable(f.lights, 3.0)) {
      ++t.all_visible;
      t.correct_when_all_visible += s.correct;
      EXPECT_TRUE(s.correct) << "frame " << i << " (" << poses[i].translation.norm()
                             << " mm): " << r.status << " " << r.message
                             << " position error " << s.position_error_mm;
    }
    if (r.status == FrameStatus::kPartialObservation) ++t.partial;
    if (r.has_pose()) {
      ++t.with_pose;
      if (s.correct && LampOnALight(f)) {
        ++t.lamp_on_a_light;
        EXPECT_LT(s.position_error_mm, 0.005 * poses[i].translation.norm())
            << "frame " << i << ": a lamp on a light";
      } else if (s.correct && r.match.estimate.covariance.valid) {
        const Eigen::Vector3d d =
            r.match.best.cam_from_station.translation - poses[i].translation;
        const Eigen::Matrix3d C =
            r.match.estimate.covariance.covariance.bottomRightCorner<3, 3>();
        t.nees_sum += d.dot(C.ldlt().solve(d));
        ++t.nees_n;
      }
    }
  }
  return t;
}

void ExpectConsistent(const Totals& t) {
  EXPECT_GE(t.all_visible, 35);
  EXPECT_EQ(t.correct_when_all_visible, t.all_visible);
  ASSERT_GT(t.nees_n, 30);
  // Mean position NEES of a consistent 3-D estimate is 3; within a factor 3
  // above (the centroid sigma is a model, not the truth) and 20 below: these
  // keyed lights' sigmas sit at the pose's default 0.02 px floor, 2-4 times
  // their error on renders whose discs are blurred before sampling (0.012 px
  // a axis before), so the mean sits near 0.2 (measured 0.215 in clear water
  // and with the reflection, 1.35 tracked in coastal water, 1.27 before the
  // pure-colour lights were windowed; 0.88-1.73 before the renderer blurred).
  const double nees = t.nees_sum / t.nees_n;
  std::printf("mean position NEES %.3f over %d frames\n", nees, t.nees_n);
  EXPECT_GT(nees, 0.15) << "covariance too pessimistic";
  EXPECT_LT(nees, 9.0) << "covariance too optimistic";
}

TEST(Approach, ClearWater) {
  ExpectConsistent(RunApproach(render::RenderOptions{}, false));
}

TEST(Approach, ReflectionAndLamps) {
  render::RenderOptions o;
  o.surface = render::WaterSurface{};
  o.surface->height_above_station_mm = 1500.0;
  o.random_lamps = 3;
  ExpectConsistent(RunApproach(o, false));
}

TEST(Approach, TrackingWithReflectionAndLamps) {
  render::RenderOptions o;
  o.surface = render::WaterSurface{};
  o.surface->height_above_station_mm = 1500.0;
  o.surface->ripple_px = 0.5;
  o.random_lamps = 3;
  o.water = *render::WaterTypeByName("coastal");
  ExpectConsistent(RunApproach(o, true));
}

}  // namespace
}  // namespace dockbench::lights

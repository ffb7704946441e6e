// The unseen-lights check (lights/unseen_lights.h): a pose that puts lights
// in clear view where the image has none is not the station.
#include "dockbench/lights/unseen_lights.h"

#include <gtest/gtest.h>

#include "dockbench/lights/frame.h"
#include "dockbench/render/render.h"
#include "fixtures.h"
#include "pipeline.h"

namespace dockbench::lights {
namespace {

using test_fixtures::FixtureCamera;
using test_fixtures::FixtureLayout;
using test_fixtures::FrontPose;
using test_fixtures::RunPipeline;

// The station with the lights at `dark` (layout indices) unlit, as a frame.
render::RenderedFrame WithDarkLights(const Layout& layout, const Rigid3d& truth,
                                     const std::vector<int>& dark) {
  Layout lit = layout;
  for (auto it = dark.rbegin(); it != dark.rend(); ++it)
    lit.landmarks.erase(lit.landmarks.begin() + *it);
  return render::RenderStation(FixtureCamera(), lit, truth, render::RenderOptions{});
}

TEST(UnseenLights, TwoDarkLightsOfEightInClearViewAreNotTheStationOneIs) {
  const Layout layout = FixtureLayout("ring8_distinguished");
  const Rigid3d truth = FrontPose(6000.0, 20.0);
  // One dark light of eight: 1 unseen <= 0.25 x 7 seen, the pose stands.
  const FrameResult one = RunPipeline(layout, WithDarkLights(layout, truth, {3}));
  ASSERT_TRUE(one.has_pose()) << FrameStatusName(one.status) << " " << one.message;
  EXPECT_EQ(one.match.best.matched, 7);
  // Two: 2 > 0.25 x 6. Which lights are dark is said by id.
  const render::RenderedFrame two = WithDarkLights(layout, truth, {2, 5});
  const FrameResult refused = RunPipeline(layout, two);
  EXPECT_EQ(refused.status, FrameStatus::kUnseenLights) << refused.message;
  EXPECT_FALSE(refused.has_pose());
  EXPECT_NE(refused.message.find(
                "puts light(s) " + std::to_string(layout.landmarks[2].id) + ", " +
                std::to_string(layout.landmarks[5].id) + " in clear view"),
            std::string::npos)
      << refused.message;
  // It is the check that refuses: without it the same frame has a pose.
  FramePipelineOptions off;
  off.max_unseen_per_seen = -1.0;
  EXPECT_TRUE(RunPipeline(layout, two, off).has_pose());
  // A looser rule takes it.
  FramePipelineOptions loose;
  loose.max_unseen_per_seen = 0.5;
  EXPECT_TRUE(RunPipeline(layout, two, loose).has_pose());
}

TEST(UnseenLights, OnlyLightsInClearViewCount) {
  const CameraModel camera = FixtureCamera();
  const Layout layout = FixtureLayout("ring8_distinguished");
  const Rigid3d truth = FrontPose(6000.0, 0.0);
  const render::RenderedFrame f =
      render::RenderStation(camera, layout, truth, render::RenderOptions{});
  const FrameResult r = RunPipeline(layout, f);
  ASSERT_TRUE(r.ok()) << r.message;
  LightAssignment a = r.match.best;
  EXPECT_TRUE(CountUnseenLights(camera, layout, r.detection.blobs, a).unseen.empty());
  a.blob_of_light[0] = -1;  // as if light 0 had not been found
  UnseenLights u = CountUnseenLights(camera, layout, r.detection.blobs, a);
  EXPECT_EQ(u.seen, 7);
  EXPECT_EQ(u.unseen, std::vector<int>{layout.landmarks[0].id});
  EXPECT_GE(u.margin_px, 16.0);
  // Shifted so that light 0 falls outside the image or within the margin
  // of its edge: not in clear view, not counted.
  for (double target_px : {-2.0 * u.margin_px, 0.5 * u.margin_px}) {
    // Move the station sideways until light 0's image lands at x = target_px
    // (a few steps: the camera has distortion).
    LightAssignment moved = a;
    for (int step = 0; step < 6; ++step) {
      const Eigen::Vector3d p_cam =
          moved.cam_from_station * layout.landmarks[0].position_in_station_mm;
      const auto px = Project(camera, p_cam);
      ASSERT_TRUE(px);
      moved.cam_from_station.translation.x() +=
          (target_px - px->x()) * p_cam.z() / camera.fx_px;
    }
    EXPECT_TRUE(
        CountUnseenLights(camera, layout, r.detection.blobs, moved).unseen.empty())
        << target_px;
  }
  // Seen from behind (the unlit side) a light is not expected either.
  LightAssignment behind = a;
  behind.cam_from_station.rotation =
      a.cam_from_station.rotation * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY());
  EXPECT_TRUE(
      CountUnseenLights(camera, layout, r.detection.blobs, behind).unseen.empty());
}

}  // namespace
}  // namespace dockbench::lights

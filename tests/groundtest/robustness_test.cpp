// The robustness study (robustness.h): its rows and what counts as correct.
#include "dockbench/groundtest/robustness.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dockbench/lights/frame.h"
#include "dockbench/pose/euler.h"
#include "dockbench/pose/synthetic.h"
#include "dockbench/render/render.h"
#include "fixtures.h"
#include "pipeline.h"

namespace dockbench::groundtest {
namespace {

using test_fixtures::FixtureCamera;
using test_fixtures::FixtureLayout;
using test_fixtures::FrontPose;
using test_fixtures::RunPipeline;

TEST(Robustness, StudyRunsAndUndeformedFramesAreCorrect) {
  RobustnessOptions o;
  o.trials = 3;
  std::string error;
  const auto rows = RunRobustnessStudy(FixtureCamera(),
                                       FixtureLayout("ring8_distinguished"), o, &error);
  ASSERT_FALSE(rows.empty()) << error;
  EXPECT_EQ(rows.front().deformation, "none");
  EXPECT_EQ(rows.front().correct, 3);
  const std::string md = RobustnessMarkdown(rows, o, "cam", "layout");
  EXPECT_NE(md.find("| blur | 10 |"), std::string::npos);
  EXPECT_NE(md.find("base rendering as given (no deformation)"), std::string::npos);
}

TEST(Robustness, AnAmbiguousOrTurnedPoseIsNotCorrect) {
  const CameraModel cam = FixtureCamera();
  const Layout layout = FixtureLayout("ring8_distinguished");
  const Rigid3d pose = FrontPose(6000);
  const render::RenderedFrame f =
      render::RenderStation(cam, layout, pose, render::RenderOptions{});
  const lights::FrameResult r = RunPipeline(layout, f);
  ASSERT_TRUE(r.has_pose());
  EXPECT_TRUE(ScoreFrame(f, pose, r).correct);
  lights::FrameResult ambiguous = r;
  ambiguous.match.status = lights::MatchStatus::kAmbiguous;
  EXPECT_FALSE(ScoreFrame(f, pose, ambiguous).correct);
  // The same assignment and position, the rotation 3 deg off: over the 2 deg bound.
  lights::FrameResult turned = r;
  turned.match.best.cam_from_station.rotation =
      RotationFromAngleAxis(Eigen::Vector3d(0, 0, 3.0 * M_PI / 180.0)) *
      r.match.best.cam_from_station.rotation;
  const FrameScore s = ScoreFrame(f, pose, turned);
  EXPECT_TRUE(s.assignment_correct);
  EXPECT_NEAR(s.rotation_error_deg, 3.0, 0.5);
  EXPECT_FALSE(s.correct);
}

}  // namespace
}  // namespace dockbench::groundtest

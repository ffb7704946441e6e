// The second look (second_look.h): a light the detection missed, looked for
// again where the frame's pose puts it. Rendered and drawn frames with known
// truth; the real case (pool frame 6415) is in pool_footage_test.cpp.
#include "dockbench/lights/second_look.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "dockbench/lights/frame.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/euler.h"
#include "dockbench/pose/layout.h"
#include "drawn_lights.h"
#include "fixtures.h"

namespace dockbench::lights {
namespace {

using test_fixtures::DrawBlueLed;
using test_fixtures::FixtureCamera;
using test_fixtures::FrontPose;
using test_fixtures::WashOutAndComb;

// A drawn LED below a white rim across the frame: the halo's upper part
// washed out, its rows combed. The detection has at best the keyed lower
// part of the halo; a look near the light finds its core, centred on the
// light to the drawing's rounding.
TEST(SecondLook, ACombedCoreBelowARimIsFoundNearItsPredictionAndNothingElseIs) {
  cv::Mat image(200, 200, CV_8UC3, cv::Scalar(80, 100, 105));
  const Eigen::Vector2d centre(100.0, 104.0);
  DrawBlueLed(&image, centre, 10.0);
  for (int r = 0; r <= 89; ++r) image.row(r).setTo(cv::Scalar(255, 255, 255));
  WashOutAndComb(&image, centre, 16.0, 2);
  DetectorOptions keyed;
  keyed.colour_key.colour = "blue";
  const LightDetection d = DetectLights(image, keyed);
  ASSERT_EQ(d.status, DetectionStatus::kOk) << d.message;
  // The detection gives the keyed part of the halo at best, well below the light.
  for (const Blob& b : d.blobs)
    ASSERT_GT((b.centroid_px - centre).norm(), 5.0) << b.centroid_px.transpose();

  // 12 px off, as a pose on a drawing a few cm off predicts it.
  const std::optional<Blob> found =
      FindKeyedLightNear(image, keyed, d, centre + Eigen::Vector2d(10.0, -7.0), 20.0);
  ASSERT_TRUE(found);
  EXPECT_TRUE(found->found_at_prediction);
  // 0.22 px here; the largest band of the core's rows alone (no closing) 0.5.
  EXPECT_LT((found->centroid_px - centre).norm(), 0.3) << found->centroid_px.transpose();
  EXPECT_GT(found->bbox.y, 89);  // the rim stayed out

  // Nothing where there is no light, on the rim (it runs out of the window),
  // beyond the radius, for a bad prediction or an unkeyed detection.
  EXPECT_FALSE(FindKeyedLightNear(image, keyed, d, {160.0, 160.0}, 20.0));
  EXPECT_FALSE(FindKeyedLightNear(image, keyed, d, {100.0, 50.0}, 20.0));
  EXPECT_FALSE(
      FindKeyedLightNear(image, keyed, d, centre + Eigen::Vector2d(30.0, 0.0), 10.0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(FindKeyedLightNear(image, keyed, d, {nan, 100.0}, 20.0));
  EXPECT_FALSE(FindKeyedLightNear(image, keyed, d, centre, nan));
  const LightDetection unkeyed = DetectLights(image, DetectorOptions{});
  EXPECT_FALSE(FindKeyedLightNear(image, DetectorOptions{}, unkeyed, centre, 20.0));
  // A white patch with no blue halo is no light.
  cv::Mat white(200, 200, CV_8UC3, cv::Scalar(80, 100, 105));
  DrawBlueLed(&white, {40.0, 40.0}, 8.0);  // something for the detection to find
  cv::circle(white, cv::Point(120, 120), 6, cv::Scalar(255, 255, 255), cv::FILLED);
  const LightDetection dw = DetectLights(white, keyed);
  ASSERT_EQ(dw.status, DetectionStatus::kOk) << dw.message;
  EXPECT_FALSE(FindKeyedLightNear(white, keyed, dw, {120.0, 120.0}, 20.0));
  // A light cut by the right edge, whose core ends a column short of it
  // because the image's last column is dimmer (as analogue video's): found,
  // and marked cut, with a sigma of a quarter of its radius; one 47 px
  // further in is found whole.
  cv::Mat edge(200, 200, CV_8UC3, cv::Scalar(80, 100, 105));
  DrawBlueLed(&edge, {40.0, 40.0}, 8.0);
  DrawBlueLed(&edge, {197.0, 120.0}, 8.0);
  DrawBlueLed(&edge, {150.0, 160.0}, 8.0);
  for (int r = 0; r < edge.rows; ++r) {
    auto& p = edge.at<cv::Vec3b>(r, edge.cols - 1);
    p = cv::Vec3b(p[0], static_cast<std::uint8_t>(p[1] * 0.75),
                  static_cast<std::uint8_t>(p[2] * 0.75));
  }
  const LightDetection de = DetectLights(edge, keyed);
  ASSERT_EQ(de.status, DetectionStatus::kOk) << de.message;
  const std::optional<Blob> cut =
      FindKeyedLightNear(edge, keyed, de, {193.0, 118.0}, 12.0);
  ASSERT_TRUE(cut);
  EXPECT_TRUE(cut->border_cut);
  EXPECT_GT(cut->centroid_sigma_px, 1.0);
  EXPECT_LT(cut->centroid_px.x(), 197.0);  // the part in view: inwards
  const std::optional<Blob> inside =
      FindKeyedLightNear(edge, keyed, de, {146.0, 158.0}, 12.0);
  ASSERT_TRUE(inside);
  EXPECT_FALSE(inside->border_cut);
  EXPECT_LT((inside->centroid_px - Eigen::Vector2d(150.0, 160.0)).norm(), 0.3);
}

// The paper's ring drawn as pool LEDs, one of them washed out and combed:
// the match without it has seven lights; the second look adds the eighth,
// through the matcher's gate, and says which blob it found. A light that is
// not there at all, or a white patch where it should be, adds nothing.
TEST(SecondLook, ThePipelineAddsAMissedLightThroughTheGate) {
  const CameraModel camera = FixtureCamera();
  const Layout layout = MakePaperStationLayout();
  const Rigid3d truth = FrontPose(3000.0, 10.0);
  std::vector<Eigen::Vector2d> px;
  for (const auto& l : layout.landmarks)
    px.push_back(*Project(camera, truth * l.position_in_station_mm));
  auto draw = [&](int skip) {
    cv::Mat image(camera.height_px, camera.width_px, CV_8UC3, cv::Scalar(80, 100, 105));
    for (int i = 0; i < static_cast<int>(px.size()); ++i)
      if (i != skip) DrawBlueLed(&image, px[i], 8.0);
    return image;
  };
  FramePipelineOptions o;
  o.detector.colour_key.colour = "blue";
  const auto ypr = YawPitchRollFromRotation(truth.rotation);
  o.match.attitude_prior = AttitudePrior{ypr.pitch_deg, ypr.roll_deg, 5.0};
  std::string error;
  const int damaged = 2;

  cv::Mat combed = draw(-1);
  WashOutAndComb(&combed, px[damaged], 13.0, 2);
  FramePipelineOptions without = o;
  without.second_look = false;
  auto p0 = FramePipeline::Create(camera, layout, without, &error);
  ASSERT_TRUE(p0) << error;
  const FrameResult before = p0->Process(combed);
  ASSERT_EQ(before.status, FrameStatus::kOk) << before.message;
  ASSERT_EQ(before.match.best.matched, 7);
  ASSERT_EQ(before.match.best.blob_of_light[damaged], -1);

  auto p1 = FramePipeline::Create(camera, layout, o, &error);
  ASSERT_TRUE(p1) << error;
  const FrameResult after = p1->Process(combed);
  ASSERT_EQ(after.status, FrameStatus::kOk) << after.message;
  EXPECT_EQ(after.match.best.matched, 8);
  const int blob = after.match.best.blob_of_light[damaged];
  ASSERT_GE(blob, 0);
  const Blob& b = after.detection.blobs[blob];
  EXPECT_TRUE(b.found_at_prediction);
  EXPECT_LT((b.centroid_px - px[damaged]).norm(), 1.0) << b.centroid_px.transpose();
  EXPECT_LT(
      (after.match.best.cam_from_station.translation - truth.translation).norm(),
      (before.match.best.cam_from_station.translation - truth.translation).norm() + 1.0);
  for (std::size_t i = 0; i < after.detection.blobs.size(); ++i)
    EXPECT_EQ(after.detection.blobs[i].found_at_prediction, static_cast<int>(i) == blob);

  // The light is not there: nothing to add.
  const FrameResult absent = p1->Process(draw(damaged));
  ASSERT_EQ(absent.status, FrameStatus::kOk) << absent.message;
  EXPECT_EQ(absent.match.best.matched, 7);
  EXPECT_EQ(absent.detection.blobs.size(), 7u);
  // A white patch where it should be: no halo, no light.
  cv::Mat patch = draw(damaged);
  cv::circle(patch, cv::Point(cvRound(px[damaged].x()), cvRound(px[damaged].y())), 5,
             cv::Scalar(255, 255, 255), cv::FILLED);
  const FrameResult white = p1->Process(patch);
  EXPECT_EQ(white.match.best.matched, 7);
  EXPECT_EQ(white.detection.blobs.size(), 7u);
}

}  // namespace
}  // namespace dockbench::lights

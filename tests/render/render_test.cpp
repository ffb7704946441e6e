// The renderer's parts: station frames (render.h), water types (water.h) and
// the paper's image deformations (deform.h), against values stated here.
#include "dockbench/render/render.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "dockbench/pose/layout.h"
#include "dockbench/pose/synthetic.h"
#include "dockbench/render/deform.h"
#include "dockbench/render/water.h"
#include "fixtures.h"

namespace dockbench::render {
namespace {

using test_fixtures::FixtureCamera;
using test_fixtures::FixtureLayout;
using test_fixtures::FrontPose;

TEST(Render, SameSeedSameImageOtherSeedOtherNoise) {
  const CameraModel cam = FixtureCamera();
  const Layout layout = MakePaperStationLayout();
  RenderOptions o;
  o.seed = 5;
  const RenderedFrame a = RenderStation(cam, layout, FrontPose(5000), o);
  const RenderedFrame b = RenderStation(cam, layout, FrontPose(5000), o);
  ASSERT_FALSE(a.image.empty());
  EXPECT_EQ(cv::norm(a.image, b.image, cv::NORM_INF), 0.0);
  o.seed = 6;
  const RenderedFrame c = RenderStation(cam, layout, FrontPose(5000), o);
  EXPECT_GT(cv::norm(a.image, c.image, cv::NORM_INF), 0.0);
  for (const auto& l : a.lights) EXPECT_TRUE(l.visible());
}

TEST(Render, RejectsInvalidOptionsWithAMessage) {
  RenderOptions o;
  o.bit_depth = 12;
  std::string error;
  EXPECT_TRUE(
      RenderStation(FixtureCamera(), MakePaperStationLayout(), FrontPose(5000), o, &error)
          .image.empty());
  EXPECT_NE(error.find("bit_depth"), std::string::npos);
}

// The rim is a white ring where its radii project, and the saturation
// spill turns a blue LED's clipped core white, as a real sensor does.
TEST(Render, TheRimIsWhereItProjectsAndTheSpillWhitensAClippedCore) {
  const CameraModel cam = FixtureCamera();
  const Layout layout = MakePaperStationLayout();
  const Rigid3d pose = FrontPose(5000, 0.0);
  RenderOptions o;
  o.power = 3.0;
  o.rim.inner_radius_mm = 200.0;
  o.rim.outer_radius_mm = 300.0;
  const RenderedFrame plain = RenderStation(cam, layout, pose, o);
  ASSERT_FALSE(plain.image.empty());
  // 250 mm from the station's centre along its x axis: on the ring; 100 mm
  // and 400 mm: off it.
  auto at = [&](const cv::Mat& image, double x_mm) {
    const auto pixel = Project(cam, pose * Eigen::Vector3d(x_mm, 0.0, 0.0));
    return image.at<cv::Vec3b>(static_cast<int>(std::lround(pixel->y())),
                               static_cast<int>(std::lround(pixel->x())));
  };
  EXPECT_GE(at(plain.image, 250.0)[2], 230);  // white: red too
  EXPECT_LE(at(plain.image, 100.0)[2], 40);
  EXPECT_LE(at(plain.image, 400.0)[2], 40);
  // A blue LED's centre: red stays dark without the spill, white with it.
  auto core_red = [&](const RenderedFrame& f) {
    const Eigen::Vector2d& p = f.lights[0].pixel;
    return f.image.at<cv::Vec3b>(static_cast<int>(std::lround(p.y())),
                                 static_cast<int>(std::lround(p.x())))[2];
  };
  EXPECT_LT(core_red(plain), 60);
  o.saturation_spill = 0.5;
  EXPECT_GE(core_red(RenderStation(cam, layout, pose, o)), 200);
  std::string error;
  o.rim.outer_radius_mm = 100.0;  // inside the inner one
  EXPECT_TRUE(RenderStation(cam, layout, pose, o, &error).image.empty());
  EXPECT_NE(error.find("rim:"), std::string::npos) << error;
  o.rim.outer_radius_mm = 300.0;
  o.saturation_spill = std::nan("");
  EXPECT_TRUE(RenderStation(cam, layout, pose, o, &error).image.empty());
  EXPECT_NE(error.find("saturation_spill"), std::string::npos) << error;
}

TEST(Water, TypesAttenuateInOrderAndUnknownNamesAreRefused) {
  const auto air = WaterTypeByName("air");
  const auto clear = WaterTypeByName("clear");
  const auto coastal = WaterTypeByName("coastal");
  const auto turbid = WaterTypeByName("turbid");
  ASSERT_TRUE(air && clear && coastal && turbid);
  EXPECT_EQ(air->attenuation_per_m_bgr, Eigen::Vector3d::Zero());
  EXPECT_EQ(air->scatter_mrad_per_m, 0.0);
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_GT(clear->attenuation_per_m_bgr[ch], 0.0);
    EXPECT_LT(clear->attenuation_per_m_bgr[ch], coastal->attenuation_per_m_bgr[ch]);
    EXPECT_LT(coastal->attenuation_per_m_bgr[ch], turbid->attenuation_per_m_bgr[ch]);
  }
  // Clear water passes blue best and red worst (Jerlov I-II).
  EXPECT_LT(clear->attenuation_per_m_bgr[0], clear->attenuation_per_m_bgr[2]);
  EXPECT_FALSE(WaterTypeByName("milk"));
  for (const char* name : {"air", "clear", "coastal", "turbid"})
    EXPECT_NE(std::string(WaterTypeNames()).find(name), std::string::npos);
}

TEST(Deform, EachDeformationDoesWhatItSays) {
  const cv::Mat grey(60, 80, CV_32FC3, cv::Scalar::all(0.5));
  ImageDeformation d;
  EXPECT_TRUE(d.IsIdentity());
  EXPECT_TRUE(d.Validate(nullptr));
  cv::Mat img = grey.clone();
  ApplyDeformation(d, &img);
  EXPECT_EQ(cv::norm(img, grey, cv::NORM_INF), 0.0);
  d.gamma = 2.0;  // out = in^gamma
  img = grey.clone();
  ApplyDeformation(d, &img);
  EXPECT_NEAR(img.at<cv::Vec3f>(30, 40)[1], 0.25, 1e-5);
  d = {};
  d.hsv_scale = 0.5;  // a grey has no saturation: its value halves
  img = grey.clone();
  ApplyDeformation(d, &img);
  EXPECT_NEAR(img.at<cv::Vec3f>(30, 40)[0], 0.25, 1e-3);
  d = {};
  d.blur_sigma_px = 3.0;  // a uniform image stays uniform
  img = grey.clone();
  ApplyDeformation(d, &img);
  EXPECT_LT(cv::norm(img, grey, cv::NORM_INF), 1e-5);
  d = {};
  d.illumination_strength = 0.5;  // unchanged at the bright spot, darker away
  img = grey.clone();
  ApplyDeformation(d, &img);
  EXPECT_NEAR(img.at<cv::Vec3f>(18, 24)[2], 0.5, 1e-3);  // (0.3 H, 0.3 W)
  EXPECT_LT(img.at<cv::Vec3f>(59, 79)[2], 0.45f);
  std::string error;
  for (auto bad :
       {ImageDeformation{-1.0, 1.0, 1.0, 0.0}, ImageDeformation{0.0, 1.5, 1.0, 0.0},
        ImageDeformation{0.0, 1.0, 0.0, 0.0}, ImageDeformation{0.0, 1.0, 1.0, 1.0}}) {
    EXPECT_FALSE(bad.Validate(&error));
    EXPECT_FALSE(error.empty());
  }
}

}  // namespace
}  // namespace dockbench::render

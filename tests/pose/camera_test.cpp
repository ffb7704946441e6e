#include "dockbench/pose/camera.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

namespace dockbench {
namespace {

CameraModel RadTan(std::initializer_list<double> coeffs) {
  CameraModel c = MakePinholeCamera(800.0, 1280, 960);
  c.fy_px = 805.0;
  c.cx_px = 645.0;
  c.cy_px = 470.0;
  c.distortion_model = DistortionModel::kRadTan;
  int i = 0;
  for (double v : coeffs) c.distortion[i++] = v;
  c.num_distortion = i;
  return c;
}

CameraModel Fisheye() {
  // f = 600 px: the image corner is at theta_d = 1.33 rad, inside the
  // model's forward hemisphere (f = 400 px would put it behind the camera).
  CameraModel c = MakePinholeCamera(600.0, 1280, 960);
  c.distortion_model = DistortionModel::kFisheye;
  c.distortion = {0.05, -0.01, 0.002, -0.0005, 0, 0, 0, 0};
  c.num_distortion = 4;
  return c;
}

void ExpectRoundTrip(const CameraModel& camera, double max_err_px) {
  std::string why;
  ASSERT_TRUE(camera.Validate(&why)) << why;
  int checked = 0;
  for (int v = 0; v <= camera.height_px; v += 40) {
    for (int u = 0; u <= camera.width_px; u += 40) {
      const Eigen::Vector2d pixel(u, v);
      const UndistortResult r = Unproject(camera, pixel);
      ASSERT_TRUE(r.ok) << "pixel " << u << "," << v << ": " << r.message;
      const auto back =
          Project(camera, Eigen::Vector3d(r.normalized.x(), r.normalized.y(), 1.0));
      ASSERT_TRUE(back);
      EXPECT_LT((*back - pixel).norm(), max_err_px) << "pixel " << u << "," << v;
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(Camera, PinholeProjectsByDefinition) {
  const CameraModel c = MakePinholeCamera(1000.0, 1280, 960);
  const auto p = Project(c, Eigen::Vector3d(100, -50, 2000));
  ASSERT_TRUE(p);
  EXPECT_DOUBLE_EQ(p->x(), 640.0 + 1000.0 * 0.05);
  EXPECT_DOUBLE_EQ(p->y(), 480.0 - 1000.0 * 0.025);
  EXPECT_FALSE(Project(c, Eigen::Vector3d(0, 0, -1)));
  EXPECT_FALSE(Project(c, Eigen::Vector3d(0, 0, 0)));
}

TEST(Camera, RadTanMatchesOpenCvFormula) {
  const CameraModel c = RadTan({-0.2, 0.05, 0.001, -0.002, 0.01});
  const double x = 0.3, y = -0.2, r2 = x * x + y * y;
  const double radial = 1 - 0.2 * r2 + 0.05 * r2 * r2 + 0.01 * r2 * r2 * r2;
  const double xd = x * radial + 2 * 0.001 * x * y + -0.002 * (r2 + 2 * x * x);
  const double yd = y * radial + 0.001 * (r2 + 2 * y * y) + 2 * -0.002 * x * y;
  const auto p = Project(c, Eigen::Vector3d(x, y, 1.0));
  EXPECT_NEAR(p->x(), 800 * xd + 645, 1e-9);
  EXPECT_NEAR(p->y(), 805 * yd + 470, 1e-9);
}

TEST(Camera, UnprojectInvertsRadTan) {
  ExpectRoundTrip(RadTan({-0.25, 0.08, 0.001, -0.0005, -0.01}), 1e-6);
}
TEST(Camera, UnprojectInvertsRationalModel) {
  ExpectRoundTrip(RadTan({0.3, -0.1, 0.0005, 0.0002, 0.02, 0.35, -0.05, 0.03}), 1e-6);
}
TEST(Camera, UnprojectInvertsFisheye) { ExpectRoundTrip(Fisheye(), 1e-6); }

TEST(Camera, UnprojectReportsFoldOverInsteadOfWrongPoint) {
  // Strong barrel distortion folds over beyond r ~ 1/sqrt(3 |k1|): pixels far
  // out have no valid preimage; the result must say so.
  CameraModel c = RadTan({-0.9});
  c.width_px = 4000;
  c.height_px = 4000;
  const UndistortResult r = Unproject(c, Eigen::Vector2d(645 + 3000, 470 + 3000));
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.message.empty());
}

TEST(Camera, FisheyePixelBeyondTheHemisphereIsRefused) {
  CameraModel c = Fisheye();
  c.fx_px = c.fy_px = 400.0;  // corner at theta_d = 2 rad: no forward ray has it
  EXPECT_FALSE(Unproject(c, Eigen::Vector2d(0, 0)).ok);
}

TEST(Camera, UnprojectRejectsNonFinitePixel) {
  EXPECT_FALSE(Unproject(RadTan({-0.2}), Eigen::Vector2d(std::nan(""), 3)).ok);
}

TEST(Camera, ValidateNamesTheProblem) {
  std::string why;
  CameraModel c = MakePinholeCamera(1000, 640, 480);
  c.fx_px = -1;
  EXPECT_FALSE(c.Validate(&why));
  EXPECT_NE(why.find("focal"), std::string::npos);
  c = MakePinholeCamera(1000, 0, 480);
  EXPECT_FALSE(c.Validate(&why));
  c = Fisheye();
  c.num_distortion = 5;
  EXPECT_FALSE(c.Validate(&why));
  c = RadTan({std::nan("")});
  EXPECT_FALSE(c.Validate(&why));
}

}  // namespace
}  // namespace dockbench

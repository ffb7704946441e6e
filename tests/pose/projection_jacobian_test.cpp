// The refinement's projection derivative (dockbench/pose/projection_jacobian.h)
// against autodiff of ProjectPoint, for every camera model the refinement
// meets: the closed form where there is one, the autodiff fallback elsewhere.
#include "dockbench/pose/projection_jacobian.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "test_util.h"

namespace dockbench {
namespace {

struct NamedCamera {
  std::string name;
  CameraModel camera;
};

std::vector<NamedCamera> Cameras() {
  std::vector<NamedCamera> out;
  CameraModel c = MakePinholeCamera(900.0, 1280, 960);
  out.push_back({"pinhole", c});
  // The donn-pool camera (fixtures/cameras/donn_pool_720x576.yaml), rounded:
  // strong barrel distortion and non-square pixels.
  c = MakePinholeCamera(626.3, 720, 576);
  c.fy_px = 687.3;
  c.cx_px = 375.2;
  c.cy_px = 227.1;
  c.skew_px = 0.8;
  c.distortion_model = DistortionModel::kRadTan;
  c.num_distortion = 5;
  c.distortion = {-0.4418, 0.3916, 0.01475, 0.000137, 0.0, 0, 0, 0};
  out.push_back({"radtan", c});
  c.num_distortion = 8;
  c.distortion = {-0.28, 0.09, 0.0008, -0.0004, -0.012, 0.05, -0.01, 0.002};
  out.push_back({"rational", c});
  CameraModel f = MakePinholeCamera(700.0, 1280, 960);
  f.distortion_model = DistortionModel::kFisheye;
  f.num_distortion = 4;
  f.distortion = {-0.02, 0.004, -0.001, 0.0002, 0, 0, 0, 0};
  out.push_back({"fisheye", f});
  CameraModel flat = out[1].camera;
  flat.flat_port = testing::TestFlatPort(12.0, 3.0, -2.0);
  out.push_back({"flat port", flat});
  CameraModel dome = out[1].camera;
  dome.dome_port = testing::TestDomePort({0.4, -0.3, 1.5});
  out.push_back({"dome port", dome});
  return out;
}

// Points across the field of view (a third beyond its edge, where barrel
// distortion bends the most) from 0.3 to 15 m.
std::vector<Eigen::Vector3d> FieldPoints(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-0.8, 0.8), z(300.0, 15000.0);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < 300; ++i) {
    const double Z = z(*rng);
    const double x = u(*rng), y = u(*rng);
    out.push_back({x * Z, y * Z, Z});
  }
  return out;
}

// Same pixel as Project to 1e-9 px and the same derivative as autodiff to 1e-9
// of its size, every model, every point.
TEST(ProjectionJacobian, MatchesAutodiffOfProjectPoint) {
  auto rng = testing::TestRng();
  const auto points = FieldPoints(&rng);
  for (const auto& [name, camera] : Cameras()) {
    int compared = 0;
    for (const auto& X : points) {
      using Jet = ceres::Jet<double, 3>;
      const Jet Xj[3] = {Jet(X.x(), 0), Jet(X.y(), 1), Jet(X.z(), 2)};
      Jet reference[2];
      Eigen::Vector2d pixel;
      Eigen::Matrix<double, 2, 3> d_pixel;
      const bool projects = ProjectPoint(camera, Xj, reference);
      ASSERT_EQ(ProjectWithJacobian(camera, X, &pixel, &d_pixel), projects)
          << name << " at " << X.transpose();
      if (!projects) continue;
      ++compared;
      for (int r = 0; r < 2; ++r) {
        EXPECT_NEAR(pixel[r], reference[r].a, 1e-9) << name << " at " << X.transpose();
        const double size = reference[r].v.norm();
        for (int k = 0; k < 3; ++k)
          EXPECT_NEAR(d_pixel(r, k), reference[r].v[k], 1e-9 * size + 1e-15)
              << name << ": d pixel[" << r << "] / dX[" << k << "] at " << X.transpose();
      }
    }
    EXPECT_GE(compared, 250) << name;  // the test must not pass by projecting nothing
  }
}

TEST(ProjectionJacobian, BehindTheCameraIsRefusedAndLeavesTheOutputs) {
  for (const auto& [name, camera] : Cameras()) {
    Eigen::Vector2d pixel(7.0, 8.0);
    Eigen::Matrix<double, 2, 3> d_pixel = Eigen::Matrix<double, 2, 3>::Constant(3.0);
    for (const Eigen::Vector3d& X :
         {Eigen::Vector3d(10, 20, -1000), Eigen::Vector3d(1, 1, 0)}) {
      EXPECT_FALSE(ProjectWithJacobian(camera, X, &pixel, &d_pixel)) << name;
      EXPECT_EQ(pixel, Eigen::Vector2d(7.0, 8.0)) << name;
      EXPECT_TRUE((d_pixel.array() == 3.0).all()) << name;
    }
  }
}

}  // namespace
}  // namespace dockbench

// The refractive solver on projected corners (no rendering, so it runs in
// the sanitized suite too): a known dome offset and flat-port distance come
// back within their stated uncertainty.
#include "dockbench/calib/refractive.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dockbench/pose/synthetic.h"
#include "test_random.h"

namespace dockbench::calib {
namespace {

CameraModel InAirCamera() {
  CameraModel c = MakePinholeCamera(800.0, 800, 600);
  c.distortion_model = DistortionModel::kRadTan;
  c.num_distortion = 5;
  c.distortion = {-0.1, 0.02, 0.0, 0.0, 0.0, 0, 0, 0};
  return c;
}

// Views of a 9 x 6 board of 25 mm squares through `camera`, its corners
// projected exactly plus Gaussian noise of sigma_px.
std::vector<CalibrationView> ProjectedViews(const CameraModel& camera, int n,
                                            double sigma_px) {
  std::mt19937_64 rng = test_random::TestRng();
  std::normal_distribution<double> noise(0.0, sigma_px);
  std::uniform_real_distribution<double> tilt(-25.0, 25.0), shift(-40.0, 40.0),
      depth(300.0, 700.0);
  std::vector<CalibrationView> views;
  for (int v = 0; v < n; ++v) {
    const Rigid3d pose =
        test_random::PoseFrom({{tilt(rng), tilt(rng), tilt(rng)},
                               {shift(rng) - 100.0, shift(rng) - 60.0, depth(rng)}});
    CalibrationView view;
    view.name = "v" + std::to_string(v);
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 9; ++c) {
        const Eigen::Vector3d X(25.0 * c, 25.0 * r, 0.0);
        const auto px = Project(camera, pose * X);
        if (!px) continue;
        view.object_points_mm.push_back(X);
        view.image_points_px.push_back(*px + Eigen::Vector2d{noise(rng), noise(rng)});
      }
    views.push_back(view);
  }
  return views;
}

TEST(Refractive, DomeOffsetFromProjectedCorners) {
  DomePort dome;
  dome.inner_radius_mm = 43.5;
  dome.outer_radius_mm = 47.3;
  dome.glass_index = 1.495;
  dome.camera_offset_mm = {1.0, -0.5, 4.0};
  CameraModel truth = InAirCamera();
  truth.dome_port = dome;
  const auto views = ProjectedViews(truth, 8, 0.1);
  DomeRefractiveOptions options;
  options.initial_dome = dome;
  options.initial_dome.camera_offset_mm.setZero();
  const RefractiveResult r = CalibrateDomePort(InAirCamera(), views, options);
  ASSERT_TRUE(r.ok()) << r.message;
  for (int k = 0; k < 3; ++k)
    EXPECT_LT(
        std::abs(r.camera.dome_port->camera_offset_mm[k] - dome.camera_offset_mm[k]),
        4.0 * r.parameter_sigma[k])
        << k << ": " << r.camera.dome_port->camera_offset_mm[k] << " +- "
        << r.parameter_sigma[k];
  EXPECT_NEAR(r.rms_px, 0.1 * std::sqrt(2.0), 0.01);  // a 2-D residual of 0.1 px per axis
  options.radius_tolerance_mm = 0.3;
  const RefractiveResult free_radii = CalibrateDomePort(InAirCamera(), views, options);
  ASSERT_TRUE(free_radii.ok()) << free_radii.message;
  EXPECT_LE(free_radii.rms_px, r.rms_px + 1e-6);
  EXPECT_LT(std::abs(free_radii.camera.dome_port->inner_radius_mm - 43.5), 0.6);
}

TEST(Refractive, FlatPortDistanceFromProjectedCorners) {
  FlatPort port;
  port.distance_mm = 30.0;
  port.glass_thickness_mm = 8.0;
  CameraModel truth = InAirCamera();
  truth.flat_port = port;
  const auto views = ProjectedViews(truth, 6, 0.1);
  RefractiveOptions options;
  options.initial_port = port;
  options.initial_port.distance_mm = 10.0;
  const RefractiveResult r = CalibrateFlatPort(InAirCamera(), views, options);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(std::abs(r.camera.flat_port->distance_mm - 30.0), 4.0 * r.parameter_sigma[0]);
}

}  // namespace
}  // namespace dockbench::calib

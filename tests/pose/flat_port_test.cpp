// The flat-port model: exact inverse pair, Snell at every interface, the
// statuses of impossible geometry, and poses computed through a port.
#include "dockbench/pose/flat_port.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dockbench/io/camera_io.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/estimate.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/synthetic.h"
#include "test_util.h"

namespace dockbench {
namespace {

CameraModel PortCamera(double tilt_x, double tilt_y, double glass_mm) {
  CameraModel c = MakePinholeCamera(700.0, 1280, 960);
  c.cx_px = 645.0;
  c.cy_px = 478.0;
  c.distortion_model = DistortionModel::kRadTan;
  c.num_distortion = 5;
  c.distortion = {-0.12, 0.04, 0.0005, -0.0003, 0.0, 0, 0, 0};
  c.flat_port = testing::TestFlatPort(glass_mm, tilt_x, tilt_y);
  return c;
}

// Forward and backward projection are inverses to 1e-9 px over the whole
// image and at every range from 0.3 to 15 m, with and without glass, with a
// tilted port.
TEST(FlatPort, ForwardAndBackwardAreInverses) {
  for (const auto& camera :
       {PortCamera(0, 0, 0), PortCamera(3.0, -2.0, 12.0), PortCamera(-8.0, 5.0, 30.0)}) {
    double worst = 0.0;
    int checked = 0;
    for (double v = 0.0; v <= camera.height_px; v += 40.0)
      for (double u = 0.0; u <= camera.width_px; u += 40.0) {
        const PortRay ray = BackProjectWaterRay(camera, {u, v});
        ASSERT_TRUE(ray.ok()) << u << " " << v << ": " << PortStatusName(ray.status);
        for (double range_mm : {300.0, 1000.0, 4000.0, 15000.0}) {
          const Eigen::Vector3d X = ray.origin_mm + range_mm * ray.direction;
          const auto px = Project(camera, X);
          ASSERT_TRUE(px) << u << " " << v << " " << range_mm;
          worst = std::max(worst, (*px - Eigen::Vector2d(u, v)).norm());
          ++checked;
        }
      }
    EXPECT_LT(worst, 1e-9) << "over " << checked << " points";
  }
}

// Snell's law holds at each interface of a traced ray.
TEST(FlatPort, SnellAtEachInterface) {
  FlatPort port;
  port.distance_mm = 30.0;
  port.tilt_x_deg = 4.0;
  port.glass_thickness_mm = 10.0;
  port.glass_index = 1.52;
  port.water_index = 1.343;
  const Eigen::Vector3d n = port.Normal();
  const Eigen::Vector3d air = Eigen::Vector3d(0.4, -0.3, 1.0).normalized();
  const PortRay ray = RefractThroughPort(port, air);
  ASSERT_TRUE(ray.ok());
  auto sin_of = [&](const Eigen::Vector3d& d) { return d.normalized().cross(n).norm(); };
  // The glass direction: from the inner hit point to the outer one.
  const Eigen::Vector3d inner = air * (port.distance_mm / air.dot(n));
  const Eigen::Vector3d glass = ray.origin_mm - inner;
  EXPECT_NEAR(glass.dot(n), port.glass_thickness_mm, 1e-9);
  EXPECT_NEAR(1.0 * sin_of(air), 1.52 * sin_of(glass), 1e-12);
  EXPECT_NEAR(1.52 * sin_of(glass), 1.343 * sin_of(ray.direction), 1e-12);
  // Forward from a point on the water ray finds the same air ray.
  const PortPoint back = AirRayToWaterPoint(port, ray.origin_mm + 2000.0 * ray.direction);
  ASSERT_TRUE(back.ok());
  EXPECT_LT((back.air_direction.normalized() - air).norm(), 1e-12);
}

TEST(FlatPort, ImpossibleGeometryGetsAStatus) {
  FlatPort port;
  port.distance_mm = 20.0;
  // A ray parallel to the port never reaches it.
  EXPECT_EQ(RefractThroughPort(port, Eigen::Vector3d(1.0, 0.0, 0.0)).status,
            PortStatus::kMissesInterface);
  EXPECT_EQ(RefractThroughPort(port, Eigen::Vector3d(0.0, 0.0, -1.0)).status,
            PortStatus::kMissesInterface);
  // A point inside the housing or on the port is not in the water.
  EXPECT_EQ(AirRayToWaterPoint(port, Eigen::Vector3d(0, 0, 10.0)).status,
            PortStatus::kNotInWater);
  // An oil-filled housing (index 1.5, above water's): steep rays reflect.
  port.inside_index = 1.5;
  // Beyond asin(1.333 / 1.5) = 62.7 deg in the oil:
  EXPECT_EQ(RefractThroughPort(port, Eigen::Vector3d(1.0, 0.0, 0.3)).status,
            PortStatus::kTotalInternalReflection);
  EXPECT_TRUE(RefractThroughPort(port, Eigen::Vector3d(1.0, 0.0, 0.8)).ok());
  // Every water point is still reached (by a ray below the critical angle).
  const PortPoint far_out =
      AirRayToWaterPoint(port, Eigen::Vector3d(5000.0, 0.0, 1000.0));
  ASSERT_TRUE(far_out.ok());
  EXPECT_TRUE(RefractThroughPort(port, far_out.air_direction).ok());
  std::string error;
  FlatPort bad;
  bad.distance_mm = 20.0;
  bad.water_index = 1.6;
  EXPECT_FALSE(bad.Validate(&error));
  EXPECT_NE(error.find("water_index"), std::string::npos);
  bad.water_index = 1.333;
  bad.tilt_x_deg = 75.0;
  EXPECT_FALSE(bad.Validate(&error));
  EXPECT_NE(error.find("tilt"), std::string::npos);
  bad.tilt_x_deg = 0.0;
  bad.distance_mm = 0.0;
  EXPECT_FALSE(bad.Validate(&error));
  CameraModel camera = PortCamera(0, 0, 0);
  camera.flat_port->glass_index = 0.5;
  EXPECT_FALSE(camera.Validate(&error));
  EXPECT_NE(error.find("glass_index"), std::string::npos);
}

TEST(FlatPort, WaterIndexFromSalinityAndTemperature) {
  double n = 0.0;
  std::string error;
  ASSERT_TRUE(WaterRefractiveIndex(0.0, 20.0, 589.0, &n, &error));
  EXPECT_NEAR(n, 1.3330, 3e-4);
  ASSERT_TRUE(WaterRefractiveIndex(35.0, 20.0, 589.0, &n, &error));
  EXPECT_NEAR(n, 1.3394, 3e-4);
  ASSERT_TRUE(WaterRefractiveIndex(35.0, 2.0, 450.0, &n, &error));
  EXPECT_GT(n, 1.343);  // cold, salty, blue: the top of the usual range
  EXPECT_FALSE(WaterRefractiveIndex(0.0, 40.0, 589.0, &n, &error));
  EXPECT_NE(error.find("temperature"), std::string::npos);
}

// The projection's derivative (through the refraction point's implicit
// function) agrees with central differences.
TEST(FlatPort, ProjectionDerivativeMatchesDifferences) {
  const CameraModel camera = PortCamera(3.0, -2.0, 12.0);
  EXPECT_TRUE(testing::ProjectionDerivativeMatches(
      camera, Eigen::Vector3d(800.0, -450.0, 3000.0), 1e-6));
}

// A pose through the port: the ring projected through the port is posed
// exactly with the port model (RPnP start from the water rays, refinement
// through the port), and a pinhole model of the same camera is wrong.
TEST(FlatPort, PoseThroughThePort) {
  const CameraModel camera = PortCamera(2.0, -1.0, 10.0);
  std::string error;
  const auto layout = io::ReadLayoutFile(
      std::string(DOCKBENCH_FIXTURES_DIR) + "/layouts/ring8_distinguished.yaml", &error);
  ASSERT_TRUE(layout) << error;
  const auto P = layout->Positions();
  for (double range_mm : {2000.0, 6000.0, 12000.0}) {
    const Rigid3d truth = MakeCamFromStation({8.0, -4.0, 3.0}, {150.0, -80.0, range_mm});
    std::vector<Eigen::Vector2d> pixels;
    for (const auto& p : P) pixels.push_back(*Project(camera, truth * p));
    const PoseEstimate e = EstimatePose(camera, P, pixels);
    ASSERT_TRUE(e.ok()) << e.message;
    EXPECT_LT((e.best().cam_from_station.translation - truth.translation).norm(),
              1e-6 * range_mm)
        << range_mm;
    EXPECT_LT(e.best().rms_px, 1e-6);
    CameraModel in_air = camera;
    in_air.flat_port.reset();
    const PoseEstimate wrong = EstimatePose(in_air, P, pixels);
    ASSERT_TRUE(wrong.ok());
    EXPECT_GT((wrong.best().cam_from_station.translation - truth.translation).norm(),
              0.1 * range_mm);
  }
}

}  // namespace
}  // namespace dockbench

namespace dockbench {
namespace {

TEST(FlatPort, CameraFilesCarryThePort) {
  CameraModel camera = PortCamera(3.0, -2.0, 12.0);
  for (const std::string& text :
       {io::CameraToRosYaml(camera), io::CameraToOpenCvYaml(camera)}) {
    std::string error;
    const auto back = io::ParseCameraYaml(text, "port.yaml", &error);
    ASSERT_TRUE(back) << error;
    ASSERT_TRUE(back->flat_port);
    EXPECT_EQ(back->flat_port->distance_mm, 25.0);
    EXPECT_EQ(back->flat_port->tilt_x_deg, 3.0);
    EXPECT_EQ(back->flat_port->glass_thickness_mm, 12.0);
    EXPECT_EQ(back->flat_port->water_index, 1.339);
  }
  const std::string base = io::CameraToRosYaml(MakePinholeCamera(700.0, 640, 480));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"flat_port: {tilt_x_deg: 2}", "flat_port.distance_mm: missing"},
      {"flat_port: {distance_mm: 20, water_index: 1.7}",
       "water_index: must be in [1.29, 1.40]"},
      {"flat_port: {distance_mm: 20, tilt_y_deg: 80}", "must be below 60 deg"},
      {"flat_port: {distance_mm: 20, glas_index: 1.5}", "glas_index: unknown field"},
  };
  for (const auto& [extra, expected] : cases) {
    std::string error;
    EXPECT_FALSE(io::ParseCameraYaml(base + extra + "\n", "port.yaml", &error)) << extra;
    EXPECT_NE(error.find(expected), std::string::npos)
        << "'" << error << "' lacks '" << expected << "'";
  }
}

}  // namespace
}  // namespace dockbench

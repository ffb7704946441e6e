// The dome-port model: a centred dome is the in-air pinhole exactly, the
// decentred one is an exact inverse pair with Snell at both spheres and a
// derivative Ceres can use, impossible geometry gets a status, poses go
// through it, and camera and port files carry it.
#include "dockbench/pose/dome_port.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "dockbench/io/camera_io.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/estimate.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/synthetic.h"
#include "test_util.h"

namespace dockbench {
namespace {

// The dome-port set's housing (../shared/data/dome-port/README.md) on a
// distorted 1440 x 1080 camera.
CameraModel DomeCamera(const Eigen::Vector3d& offset_mm) {
  CameraModel c = MakePinholeCamera(2425.0, 1440, 1080);
  c.fy_px = 2430.0;
  c.cx_px = 765.0;
  c.cy_px = 570.0;
  c.distortion_model = DistortionModel::kRadTan;
  c.num_distortion = 5;
  c.distortion = {-0.37, 0.2, 0.0015, 0.0004, 0.0, 0, 0, 0};
  c.dome_port = testing::TestDomePort(offset_mm);
  return c;
}

CameraModel InAir(CameraModel c) {
  c.dome_port.reset();
  return c;
}

// A centred dome bends no ray: every pixel's ray in the water is the in-air
// ray (its origin on the outer sphere, on that ray), and projection through
// the dome is the in-air projection to rounding.
TEST(DomePort, CentredDomeIsTheInAirPinhole) {
  const CameraModel dome = DomeCamera(Eigen::Vector3d::Zero());
  const CameraModel air = InAir(dome);
  double worst_px = 0.0, worst_angle = 0.0;
  for (double v = 0.0; v <= dome.height_px; v += 60.0)
    for (double u = 0.0; u <= dome.width_px; u += 60.0) {
      const PortRay ray = BackProjectWaterRay(dome, {u, v});
      const PortRay straight = BackProjectWaterRay(air, {u, v});
      ASSERT_TRUE(ray.ok() && straight.ok()) << u << " " << v;
      worst_angle = std::max(worst_angle, ray.direction.cross(straight.direction).norm());
      EXPECT_NEAR(ray.origin_mm.norm(), 47.302, 1e-9);
      EXPECT_LT(ray.origin_mm.normalized().cross(straight.direction).norm(), 1e-12);
      for (double range_mm : {100.0, 1000.0, 10000.0}) {
        const Eigen::Vector3d X = straight.direction * range_mm;
        worst_px = std::max(worst_px, (*Project(dome, X) - *Project(air, X)).norm());
      }
    }
  EXPECT_LT(worst_angle, 1e-12);
  EXPECT_LT(worst_px, 1e-9);
}

// Decentred (the source's estimate, about 7 mm behind the centre, and a
// lateral offset): forward and backward projection are inverses to 1e-8 px
// over the image at every range from 0.1 to 15 m.
TEST(DomePort, ForwardAndBackwardAreInverses) {
  for (const Eigen::Vector3d& offset :
       {Eigen::Vector3d(-0.03, 0.08, -7.2), Eigen::Vector3d(3.0, -2.0, 5.0),
        Eigen::Vector3d(0.0, 0.0, 15.0)}) {
    const CameraModel camera = DomeCamera(offset);
    double worst = 0.0;
    int checked = 0;
    for (double v = 0.0; v <= camera.height_px; v += 60.0)
      for (double u = 0.0; u <= camera.width_px; u += 60.0) {
        const PortRay ray = BackProjectWaterRay(camera, {u, v});
        ASSERT_TRUE(ray.ok()) << u << " " << v << ": " << PortStatusName(ray.status);
        for (double range_mm : {100.0, 1000.0, 4000.0, 15000.0}) {
          const Eigen::Vector3d X = ray.origin_mm + range_mm * ray.direction;
          const auto px = Project(camera, X);
          ASSERT_TRUE(px) << u << " " << v << " " << range_mm;
          worst = std::max(worst, (*px - Eigen::Vector2d(u, v)).norm());
          ++checked;
        }
      }
    EXPECT_LT(worst, 1e-8) << "offset " << offset.transpose() << ", over " << checked
                           << " points";
  }
}

// Snell's law at both spheres of a traced ray, the path in one plane with
// the dome centre, and the exit point on the outer sphere.
TEST(DomePort, SnellAtBothSpheres) {
  const CameraModel camera = DomeCamera({2.0, -1.5, -7.0});
  const DomePort& dome = *camera.dome_port;
  const Eigen::Vector3d C = dome.CentreInCameraMm();
  const UndistortResult u = Unproject(camera, {1300.0, 150.0});
  ASSERT_TRUE(u.ok);
  const Eigen::Vector3d d0 =
      Eigen::Vector3d(u.normalized.x(), u.normalized.y(), 1.0).normalized();
  const PortRay ray = RefractThroughDome(dome, d0);
  ASSERT_TRUE(ray.ok());
  EXPECT_NEAR((ray.origin_mm - C).norm(), dome.outer_radius_mm, 1e-9);
  // Back from the exit point: the in-glass segment ends on the inner sphere
  // where the air ray meets it.
  const double b = d0.dot(-C),
               c = C.squaredNorm() - dome.inner_radius_mm * dome.inner_radius_mm;
  const Eigen::Vector3d x1 = (-b + std::sqrt(b * b - c)) * d0;
  const Eigen::Vector3d d1 = (ray.origin_mm - x1).normalized();
  const Eigen::Vector3d n1 = (x1 - C).normalized(), n2 = (ray.origin_mm - C).normalized();
  EXPECT_NEAR(dome.inside_index * d0.cross(n1).norm(),
              dome.glass_index * d1.cross(n1).norm(), 1e-12);
  EXPECT_NEAR(dome.glass_index * d1.cross(n2).norm(),
              dome.water_index * ray.direction.cross(n2).norm(), 1e-12);
  // Coplanar with the centre: the plane of C, the camera centre and d0.
  const Eigen::Vector3d normal = C.cross(d0).normalized();
  EXPECT_LT(std::abs(normal.dot(ray.direction)), 1e-12);
  EXPECT_LT(std::abs(normal.dot(ray.origin_mm)), 1e-9);
  // Decentred, the water ray is not the air ray.
  EXPECT_GT(ray.direction.cross(d0).norm(), 1e-4);
}

TEST(DomePort, ImpossibleGeometryGetsAStatus) {
  DomePort dome = *DomeCamera({0.0, 0.0, -7.0}).dome_port;
  std::string error;
  EXPECT_TRUE(dome.Validate(&error)) << error;
  // Inside the dome, or in its shell: not in the water.
  EXPECT_EQ(AirRayToWaterPoint(dome, {0.0, 0.0, 20.0}).status, PortStatus::kNotInWater);
  EXPECT_EQ(AirRayToWaterPoint(dome, {0.0, 0.0, 7.0 + 45.0}).status,
            PortStatus::kNotInWater);
  EXPECT_EQ(AirRayToWaterPoint(dome, {0.0, 0.0, std::nan("")}).status,
            PortStatus::kNotInWater);
  EXPECT_TRUE(AirRayToWaterPoint(dome, {0.0, 0.0, 1000.0}).ok());
  EXPECT_FALSE(RefractThroughDome(dome, {std::nan(""), 0.0, 1.0}).ok());
  // A strongly decentred camera behind a dense shell: grazing rays reflect.
  DomePort grazing = dome;
  grazing.camera_offset_mm = {0.85 * dome.inner_radius_mm, 0.0, 0.0};
  grazing.inside_index = 1.9;
  grazing.glass_index = 1.0;
  EXPECT_EQ(RefractThroughDome(grazing, {0.0, 0.0, 1.0}).status,
            PortStatus::kTotalInternalReflection);
  // What Validate refuses.
  const std::vector<std::pair<std::function<void(DomePort*)>, std::string>> cases = {
      {[](DomePort* d) { d->outer_radius_mm = d->inner_radius_mm; },
       "must exceed inner_radius_mm"},
      {[](DomePort* d) { d->inner_radius_mm = 0.0; },
       "inner_radius_mm: must be in (0, 1e5]"},
      {[](DomePort* d) {
         d->camera_offset_mm = {0.0, 0.0, -40.0};
       },
       "inside the dome"},
      {[](DomePort* d) { d->camera_offset_mm.x() = std::nan(""); }, "non-finite"},
      {[](DomePort* d) { d->water_index = 1.6; }, "water_index: must be in [1.29, 1.40]"},
  };
  for (const auto& [change, expected] : cases) {
    DomePort d = dome;
    change(&d);
    EXPECT_FALSE(d.Validate(&error)) << expected;
    EXPECT_NE(error.find(expected), std::string::npos)
        << "'" << error << "' lacks '" << expected << "'";
  }
}

// The projection's derivative (through the refraction angle's implicit
// function) agrees with central differences.
TEST(DomePort, ProjectionDerivativeMatchesDifferences) {
  const CameraModel camera = DomeCamera({1.0, -0.5, -7.2});
  for (const Eigen::Vector3d& X :
       {Eigen::Vector3d(120.0, -90.0, 600.0), Eigen::Vector3d(-40.0, 70.0, 3000.0)})
    EXPECT_TRUE(testing::ProjectionDerivativeMatches(camera, X, 1e-5)) << X.transpose();
}

// Decentred, no single pinhole is right at every range: the in-air pinhole's
// error for points on the dome camera's rays changes with range, by more
// than a pixel from 0.3 to 10 m for the source's 7 mm.
TEST(DomePort, DecentringGivesARangeDependentError) {
  const CameraModel camera = DomeCamera({-0.03, 0.08, -7.2});
  const CameraModel air = InAir(camera);
  auto error_at = [&](double range_mm) {
    double sq = 0.0;
    int n = 0;
    for (double v = 60.0; v < camera.height_px; v += 120.0)
      for (double u = 60.0; u < camera.width_px; u += 120.0) {
        const PortRay ray = BackProjectWaterRay(camera, {u, v});
        sq += (*Project(air, ray.origin_mm + range_mm * ray.direction) -
               Eigen::Vector2d(u, v))
                  .squaredNorm();
        ++n;
      }
    return std::sqrt(sq / n);
  };
  const double near = error_at(300.0), far = error_at(10000.0);
  EXPECT_GT(far, 1.0);
  EXPECT_GT(std::abs(near - far), 1.0) << near << " " << far;
}

// The ring posed through the dome with the dome model is exact; the in-air
// pinhole of the same camera is off.
TEST(DomePort, PoseThroughTheDome) {
  const CameraModel camera = DomeCamera({0.5, -0.4, -7.2});
  std::string error;
  const auto layout = io::ReadLayoutFile(
      std::string(DOCKBENCH_FIXTURES_DIR) + "/layouts/ring8_distinguished.yaml", &error);
  ASSERT_TRUE(layout) << error;
  const auto P = layout->Positions();
  for (double range_mm : {4000.0, 8000.0, 15000.0}) {
    const Rigid3d truth = MakeCamFromStation({4.0, -2.0, 3.0}, {60.0, -40.0, range_mm});
    std::vector<Eigen::Vector2d> pixels;
    for (const auto& p : P) pixels.push_back(*Project(camera, truth * p));
    const PoseEstimate e = EstimatePose(camera, P, pixels);
    ASSERT_TRUE(e.ok()) << e.message;
    EXPECT_LT((e.best().cam_from_station.translation - truth.translation).norm(),
              1e-6 * range_mm)
        << range_mm;
    EXPECT_LT(e.best().rms_px, 1e-6);
    const PoseEstimate wrong = EstimatePose(InAir(camera), P, pixels);
    ASSERT_TRUE(wrong.ok());
    EXPECT_GT((wrong.best().cam_from_station.translation - truth.translation).norm(),
              1e-3 * range_mm);
  }
}

TEST(DomePort, CameraAndPortFilesCarryTheDome) {
  const CameraModel camera = DomeCamera({-0.03, 0.08, -7.2});
  for (const std::string& text :
       {io::CameraToRosYaml(camera), io::CameraToOpenCvYaml(camera)}) {
    std::string error;
    const auto back = io::ParseCameraYaml(text, "dome.yaml", &error);
    ASSERT_TRUE(back) << error;
    ASSERT_TRUE(back->dome_port);
    EXPECT_FALSE(back->flat_port);
    EXPECT_EQ(back->dome_port->inner_radius_mm, 43.552);
    EXPECT_EQ(back->dome_port->outer_radius_mm, 47.302);
    EXPECT_EQ(back->dome_port->camera_offset_mm, camera.dome_port->camera_offset_mm);
    EXPECT_EQ(back->dome_port->glass_index, 1.495);
  }
  const std::string base = io::CameraToRosYaml(MakePinholeCamera(700.0, 640, 480));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"dome_port: {outer_radius_mm: 50}", "dome_port.inner_radius_mm: missing"},
      {"dome_port: {inner_radius_mm: 40}", "give outer_radius_mm or thickness_mm"},
      {"dome_port: {inner_radius_mm: 40, outer_radius_mm: 44, camera_offset_mm: [1, 2]}",
       "expected [x, y, z]"},
      {"dome_port: {inner_radius_mm: 40, outer_radius_mm: 44, camera_offset_mm: [0, 0, "
       "39]}",
       "inside the dome"},
      {"dome_port: {inner_radius_mm: 40, thickness_mm: 4}\nflat_port: {distance_mm: 20}",
       "not both"},
  };
  for (const auto& [extra, expected] : cases) {
    std::string error;
    EXPECT_FALSE(io::ParseCameraYaml(base + extra + "\n", "dome.yaml", &error)) << extra;
    EXPECT_NE(error.find(expected), std::string::npos)
        << "'" << error << "' lacks '" << expected << "'";
  }
  // A port description: type dome (or inner_radius_mm), thickness for the
  // outer radius, water from salinity and temperature.
  std::string error;
  const auto port = io::ParsePortYaml(
      "type: dome\ninner_radius_mm: 43.552\nthickness_mm: 3.75\nglass_index: 1.495\n"
      "water: {salinity_ppt: 0, temperature_c: 20, wavelength_nm: 589}\n",
      "dome.yaml", &error);
  ASSERT_TRUE(port) << error;
  ASSERT_TRUE(port->dome);
  EXPECT_FALSE(port->flat);
  EXPECT_NEAR(port->dome->outer_radius_mm, 47.302, 1e-12);
  EXPECT_NEAR(port->WaterIndex(), 1.3330, 2e-4);
  EXPECT_EQ(port->dome->camera_offset_mm, Eigen::Vector3d::Zero());
  EXPECT_TRUE(
      io::ParsePortYaml("inner_radius_mm: 40\nouter_radius_mm: 44\n", "dome.yaml", &error)
          ->dome);
  EXPECT_TRUE(io::ParsePortYaml("distance_mm: 20\n", "flat.yaml", &error)->flat);
  EXPECT_FALSE(io::ParsePortYaml("type: cylinder\ndistance_mm: 20\n", "p.yaml", &error));
  EXPECT_NE(error.find("type: unknown port type 'cylinder'"), std::string::npos) << error;
  EXPECT_FALSE(io::ParsePortYaml("type: dome\ndistance_mm: 20\n", "p.yaml", &error));
  EXPECT_NE(error.find("distance_mm: unknown field"), std::string::npos) << error;
}

}  // namespace
}  // namespace dockbench

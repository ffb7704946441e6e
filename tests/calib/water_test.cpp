// Underwater calibration: the flat-port model recovered from rendered
// in-water views, the prediction without water images, and the real
// laser3d air/water pair.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "dockbench/calib/calibrate.h"
#include "dockbench/calib/compare.h"
#include "dockbench/calib/detect.h"
#include "dockbench/calib/port_prediction.h"
#include "dockbench/calib/refractive.h"
#include "dockbench/calib/render_target.h"
#include "dockbench/pose/synthetic.h"
#include "test_data.h"

namespace dockbench {
namespace {

CameraModel InAir() {
  CameraModel c = MakePinholeCamera(520.0, 640, 480);
  c.fy_px = 521.0;
  c.cx_px = 322.0;
  c.cy_px = 238.0;
  c.distortion_model = DistortionModel::kRadTan;
  c.num_distortion = 5;
  c.distortion = {-0.18, 0.05, 0.0004, -0.0002, 0.0, 0, 0, 0};
  return c;
}

FlatPort TruePort() {
  FlatPort p;
  p.distance_mm = 40.0;
  p.tilt_x_deg = 2.0;
  p.tilt_y_deg = -3.0;
  p.glass_thickness_mm = 8.0;
  p.glass_index = 1.49;
  p.water_index = 1.337;
  return p;
}

CalibrationTarget Board() {
  CalibrationTarget t;
  t.cols = 9;
  t.rows = 6;
  t.square_mm = 25.0;
  return t;
}

PixelRayFunction PortRays(const CameraModel& camera) {
  return [camera](const Eigen::Vector2d& px, Eigen::Vector3d* origin, Eigen::Vector3d* direction) {
    const PortRay ray = BackProjectWaterRay(camera, px);
    if (!ray.ok()) return false;
    *origin = ray.origin_mm;
    *direction = ray.direction;
    return true;
  };
}

// Rendered views through the port (ray-traced per pixel), detected.
std::vector<CalibrationView> WaterViews(const CameraModel& port_camera, int n, double noise) {
  const CalibrationTarget board = Board();
  TargetRenderOptions render;
  render.noise_sigma = noise;
  const TargetRenderer renderer(PortRays(port_camera), port_camera.width_px, port_camera.height_px, board, render);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> tilt(-30.0, 30.0), shift(-60.0, 60.0), depth(650.0, 950.0);
  std::vector<CalibrationView> views;
  for (int i = 0; views.size() < static_cast<std::size_t>(n) && i < 5 * n; ++i) {
    const Rigid3d pose = MakeCamFromStation({tilt(rng), tilt(rng), tilt(rng) / 2}, {shift(rng) - 100.0, shift(rng) - 60.0, depth(rng)});
    const ViewDetection d = DetectTargetInImage(renderer.Render(pose, i), "w" + std::to_string(i), board);
    if (d.found) views.push_back(ViewFromDetection(d, board));
  }
  return views;
}

// The port of rendered in-water views is recovered from the corners with
// the in-air intrinsics fixed, starting from a port 30 mm off and untilted.
TEST(CalibWater, RecoversTheFlatPortFromRenderedViews) {
  CameraModel truth = InAir();
  truth.flat_port = TruePort();
  const auto views = WaterViews(truth, 12, 1.0);
  ASSERT_GE(views.size(), 10u);
  RefractiveOptions options;
  options.initial_port = TruePort();
  options.initial_port.distance_mm = 10.0;
  options.initial_port.tilt_x_deg = options.initial_port.tilt_y_deg = 0.0;
  const RefractiveResult r = CalibrateFlatPort(InAir(), views, options);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.parameter_sigma.size(), 4u);
  const FlatPort& p = *r.camera.flat_port;
  EXPECT_LT(std::abs(p.distance_mm - 40.0), 4.0 * r.parameter_sigma[0] + 0.5);
  EXPECT_LT(std::abs(p.tilt_x_deg - 2.0), 4.0 * r.parameter_sigma[1] + 0.05);
  EXPECT_LT(std::abs(p.tilt_y_deg + 3.0), 4.0 * r.parameter_sigma[2] + 0.05);
  EXPECT_LT(r.rms_px, 0.15);
  // Held-out views posed through the recovered port fit as well as the
  // training views: the model does not overfit.
  const CrossValidation cv = CrossValidateFlatPort(InAir(), views, options, 3);
  ASSERT_TRUE(cv.ok) << cv.message;
  EXPECT_LT(cv.test_rms_px_all, 1.5 * cv.train_rms_px_all);
}

// Back-projection of the flat port as the renderer uses it, and the
// statuses of the refractive solver's bad input.
TEST(CalibWater, RefractiveBadInputGetsAStatus) {
  CameraModel truth = InAir();
  truth.flat_port = TruePort();
  const auto views = WaterViews(truth, 4, 0.0);
  ASSERT_GE(views.size(), 3u);
  RefractiveOptions options;
  options.initial_port = TruePort();
  EXPECT_EQ(CalibrateFlatPort(truth, views, options).status, PoseStatus::kInvalidInput);  // has a port already
  EXPECT_EQ(CalibrateFlatPort(InAir(), {views[0], views[1]}, options).status, PoseStatus::kTooFewPoints);
  options.initial_port.tilt_x_deg = 70.0;
  const RefractiveResult r = CalibrateFlatPort(InAir(), views, options);
  EXPECT_EQ(r.status, PoseStatus::kInvalidOptions);
  EXPECT_NE(r.message.find("tilt"), std::string::npos);
  options.initial_port = TruePort();
  options.initial_port.water_index = 1.6;
  EXPECT_EQ(CalibrateFlatPort(InAir(), views, options).status, PoseStatus::kInvalidOptions);
}

// A port at (almost) zero distance keeps the camera central: its best pinhole
// is as right at every range as at any. At 40 mm it is not: the error is largest close up.
TEST(CalibWater, PinholeApproximationByRange) {
  std::vector<double> ranges = {1000, 2000, 5000, 15000};
  CameraModel thin = InAir();
  thin.flat_port = TruePort();
  thin.flat_port->distance_mm = 1e-3;
  thin.flat_port->glass_thickness_mm = 0.0;
  const EquivalentPinhole central = FitEquivalentPinhole(thin);
  ASSERT_TRUE(central.ok) << central.message;
  EXPECT_NEAR(central.pinhole.fx_px / (InAir().fx_px * 1.337), 1.0, 0.01);
  EXPECT_GT(central.pinhole.distortion[0], InAir().distortion[0]);  // water adds pincushion
  const auto flat = PinholeErrorByRange(thin, central.pinhole, ranges, {});
  for (const auto& e : flat) {
    // The radtan polynomial's limit over a wide view (k3 held), not range.
    EXPECT_LT(e.rms_px, 0.6) << e.range_mm;
    EXPECT_NEAR(e.rms_px, flat.front().rms_px, 0.01) << e.range_mm;  // no range dependence
    EXPECT_TRUE(std::isnan(e.position_error_mm));                     // no layout given
  }
  CameraModel port = InAir();
  port.flat_port = TruePort();
  const EquivalentPinhole best = FitEquivalentPinhole(port);
  ASSERT_TRUE(best.ok) << best.message;
  std::vector<Eigen::Vector3d> ring;
  for (int i = 0; i < 8; ++i)
    ring.emplace_back(250.0 * std::cos(i * M_PI / 4), 250.0 * std::sin(i * M_PI / 4), 0.0);
  const auto by_range = PinholeErrorByRange(port, best.pinhole, ranges, ring);
  EXPECT_GT(by_range.front().rms_px, 2.0 * std::min(by_range[1].rms_px, by_range[2].rms_px));
  for (const auto& e : by_range) {
    EXPECT_TRUE(std::isfinite(e.position_error_mm)) << e.range_mm;
    EXPECT_LT(e.position_error_percent, 5.0) << e.range_mm;
  }
  // The same pixels posed through the port model itself are exact: the
  // error above is the pinhole's alone.
  const auto exact = PinholeErrorByRange(port, port, ranges, ring);
  for (const auto& e : exact) EXPECT_LT(e.position_error_mm, 1e-3) << e.range_mm;
  EXPECT_FALSE(FitEquivalentPinhole(InAir()).ok);  // no port to predict from
}

}  // namespace
}  // namespace dockbench

namespace dockbench {
namespace {

using test_data::SharedData;

TEST(CalibWaterRealData, Laser3dAllThreeModels) {
  const std::string air = SharedData("laser3d-air"), water = SharedData("laser3d-water");
  if (air.empty() || water.empty()) GTEST_SKIP() << "DOCKBENCH_SHARED_DATA/laser3d-* not available";
  CalibrationTarget board;
  board.cols = 6;
  board.rows = 5;
  board.square_mm = 33.8;
  CalibrationOptions fix_k3;
  fix_k3.fix_k3 = true;
  const CalibrationResult a = CalibrateCamera(test_data::ViewsWithTarget(air, board), 648, 486, fix_k3);
  ASSERT_TRUE(a.ok());
  const auto water_views = test_data::ViewsWithTarget(water, board);
  const CalibrationResult w = CalibrateCamera(water_views, 648, 486, fix_k3);
  ASSERT_TRUE(w.ok());
  EXPECT_NEAR(w.rms_px, 0.268, 0.01);
  EXPECT_NEAR(w.camera.fx_px / a.camera.fx_px, 1.338, 0.01);
  // Model 2: the same start from 5 mm or 200 mm reaches the same port; the
  // water index, when estimated, is water's.
  for (double start_mm : {5.0, 200.0}) {
    RefractiveOptions options;
    options.initial_port.distance_mm = start_mm;
    const RefractiveResult r = CalibrateFlatPort(a.camera, water_views, options);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_NEAR(r.camera.flat_port->distance_mm, 39.0, 1.0) << start_mm;
    EXPECT_LT(r.rms_px, 0.35);
    options.estimate_water_index = true;
    const RefractiveResult n = CalibrateFlatPort(a.camera, water_views, options);
    ASSERT_TRUE(n.ok()) << n.message;
    EXPECT_NEAR(n.camera.flat_port->water_index, 1.333, 0.01);
  }
  // Model 3 from the in-air intrinsics and a thin port alone is closer to the
  // in-water pinhole than focal x 1.333 (after the rotation that aligns the
  // two frames): it predicts k1's change of sign, the hand rule cannot.
  CameraModel thin = a.camera;
  FlatPort port;
  port.distance_mm = 1.0;
  port.water_index = 1.333;
  thin.flat_port = port;
  const EquivalentPinhole predicted = FitEquivalentPinhole(thin);
  ASSERT_TRUE(predicted.ok) << predicted.message;
  EXPECT_GT(predicted.pinhole.distortion[0], 0.0);
  const ProjectionDifference p = CompareProjectionsAligned(predicted.pinhole, w.camera);
  const ProjectionDifference h = CompareProjectionsAligned(ScaledFocalPinhole(a.camera, 1.333), w.camera);
  ASSERT_GT(p.compared, 0);
  EXPECT_LT(p.rms_px, 0.5 * h.rms_px) << p.rms_px << " vs " << h.rms_px;
  EXPECT_NEAR(predicted.pinhole.fx_px / w.camera.fx_px, 1.0, 0.01);
}

}  // namespace
}  // namespace dockbench

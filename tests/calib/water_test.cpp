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
  printf("d %g +- %g tilt %g %g +- %g %g rms %g\n", p.distance_mm, r.parameter_sigma[0], p.tilt_x_deg, p.tilt_y_deg, r.parameter_sigma[1], r.parameter_sigma[2], r.rms_px);
  EXPECT_LT(std::abs(p.distance_mm - 40.0), 4.0 * r.parameter_sigma[0] + 0.5);
  EXPECT_LT(std::abs(p.tilt_x_deg - 2.0), 4.0 * r.parameter_sigma[1] + 0.05);
  EXPECT_LT(std::abs(p.tilt_y_deg + 3.0), 4.0 * r.parameter_sigma[2] + 0.05);
  EXPECT_LT(r.rms_px, 0.15);
  // A pinhole re-calibration of the same views fits worse: it cannot be
  // right at every depth of the boards.
  CalibrationOptions pinhole_options;
  pinhole_options.fix_k3 = true;
  const CalibrationResult pinhole = CalibrateCamera(views, 640, 480, pinhole_options);
  ASSERT_TRUE(pinhole.ok()) << pinhole.message;
  printf("pinhole rms %g fx %g\n", pinhole.rms_px, pinhole.camera.fx_px);
}

}  // namespace
}  // namespace dockbench

namespace dockbench {
namespace {

std::string SharedData(const char* set) {
  const char* root = std::getenv("DOCKBENCH_SHARED_DATA");
  if (!root || !*root) return "";
  const std::string path = std::string(root) + "/" + set;
  return ListImages(path).empty() ? "" : path;
}

std::vector<CalibrationView> Detect(const std::string& dir, const CalibrationTarget& t) {
  std::vector<CalibrationView> views;
  for (const auto& path : ListImages(dir)) {
    const ViewDetection d = DetectTarget(path, t);
    if (d.found) views.push_back(ViewFromDetection(d, t));
  }
  return views;
}

TEST(CalibWaterRealData, Laser3dAllThreeModels) {
  const std::string air = SharedData("laser3d-air"), water = SharedData("laser3d-water");
  if (air.empty() || water.empty()) GTEST_SKIP() << "DOCKBENCH_SHARED_DATA/laser3d-* not available";
  CalibrationTarget board;
  board.cols = 6;
  board.rows = 5;
  board.square_mm = 33.8;
  CalibrationOptions fix_k3;
  fix_k3.fix_k3 = true;
  const CalibrationResult a = CalibrateCamera(Detect(air, board), 648, 486, fix_k3);
  ASSERT_TRUE(a.ok());
  const auto water_views = Detect(water, board);
  const CalibrationResult w = CalibrateCamera(water_views, 648, 486, fix_k3);
  ASSERT_TRUE(w.ok());
  printf("air fx %g k1 %g rms %g; water pinhole fx %g k1 %g k2 %g rms %g\n", a.camera.fx_px, a.camera.distortion[0], a.rms_px, w.camera.fx_px, w.camera.distortion[0], w.camera.distortion[1], w.rms_px);
  for (double d0 : {5.0, 50.0, 200.0}) {
    RefractiveOptions options;
    options.initial_port.distance_mm = d0;
    options.initial_port.glass_thickness_mm = 0.0;
    const RefractiveResult r = CalibrateFlatPort(a.camera, water_views, options);
    ASSERT_TRUE(r.ok()) << r.message;
    printf("start d %g: d %g +- %g tilt %g %g rms %g\n", d0, r.camera.flat_port->distance_mm, r.parameter_sigma[0], r.camera.flat_port->tilt_x_deg, r.camera.flat_port->tilt_y_deg, r.rms_px);
    options.estimate_water_index = true;
    const RefractiveResult r2 = CalibrateFlatPort(a.camera, water_views, options);
    printf("  with index: d %g +- %g n %g +- %g rms %g\n", r2.camera.flat_port->distance_mm, r2.parameter_sigma[0], r2.camera.flat_port->water_index, r2.parameter_sigma[3], r2.rms_px);
  }
  for (double d : {0.01, 10.0, 50.0}) {
    CameraModel pc = a.camera;
    FlatPort p; p.distance_mm = d; p.water_index = 1.333;
    pc.flat_port = p;
    const EquivalentPinhole e = FitEquivalentPinhole(pc);
    ASSERT_TRUE(e.ok) << e.message;
    double rp = 0, rs = 0; const auto dp = CompareProjectionsAligned(e.pinhole, w.camera, 20, &rp), ds = CompareProjectionsAligned(ScaledFocalPinhole(a.camera, 1.333), w.camera, 20, &rs); printf("rot %g %g\n", rp, rs);
    printf("predict d %g: fx %g k1 %g k2 %g rms %g; vs water pinhole rms %g max %g; scaled rms %g max %g\n", d, e.pinhole.fx_px, e.pinhole.distortion[0], e.pinhole.distortion[1], e.rms_px, dp.rms_px, dp.max_px, ds.rms_px, ds.max_px);
  }
}

}  // namespace
}  // namespace dockbench

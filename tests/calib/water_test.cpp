// Underwater calibration: the flat- and dome-port models recovered from
// rendered in-water views, the prediction without water images, and the
// real laser3d (flat) and dome-port air/water pairs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "dockbench/calib/calibrate.h"
#include "dockbench/calib/compare.h"
#include "dockbench/calib/detect.h"
#include "dockbench/calib/port_prediction.h"
#include "dockbench/calib/refractive.h"
#include "dockbench/calib/water_report.h"
#include "dockbench/pose/synthetic.h"
#include "dockbench/render/target.h"
#include "test_data.h"
#include "test_random.h"

namespace dockbench::calib {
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

render::PixelRayFunction PortRays(const CameraModel& camera) {
  return [camera](const Eigen::Vector2d& px, Eigen::Vector3d* origin,
                  Eigen::Vector3d* direction) {
    const PortRay ray = BackProjectWaterRay(camera, px);
    if (!ray.ok()) return false;
    *origin = ray.origin_mm;
    *direction = ray.direction;
    return true;
  };
}

// Rendered views through the port (ray-traced per pixel), detected.
std::vector<CalibrationView> WaterViews(const CameraModel& port_camera, int n,
                                        double noise, double near_mm = 650.0,
                                        double far_mm = 950.0) {
  const CalibrationTarget board = Board();
  render::TargetRenderOptions render;
  render.noise_sigma = noise;
  const render::TargetRenderer renderer(PortRays(port_camera), port_camera.width_px,
                                        port_camera.height_px, board, render);
  std::mt19937_64 rng = test_random::TestRng();
  std::uniform_real_distribution<double> tilt(-30.0, 30.0), shift(-60.0, 60.0),
      depth(near_mm, far_mm);
  std::vector<CalibrationView> views;
  for (int i = 0; views.size() < static_cast<std::size_t>(n) && i < 20 * n; ++i) {
    const Rigid3d pose =
        test_random::PoseFrom({{tilt(rng), tilt(rng), tilt(rng) / 2},
                               {shift(rng) - 100.0, shift(rng) - 60.0, depth(rng)}});
    // The board and its paper margin well inside the image, as a careful
    // user frames it: corners at the border are where detection drifts.
    bool inside = true;
    for (double x : {-1.0, board.cols + 0.0})
      for (double y : {-1.0, board.rows + 0.0}) {
        const auto px = Project(
            port_camera,
            pose * Eigen::Vector3d(x * board.square_mm, y * board.square_mm, 0.0));
        inside = inside && px && px->x() > 20.0 && px->y() > 20.0 &&
                 px->x() < port_camera.width_px - 20.0 &&
                 px->y() < port_camera.height_px - 20.0;
      }
    if (!inside) continue;
    const ViewDetection d =
        DetectTargetInImage(renderer.Render(pose, i), "w" + std::to_string(i), board);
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
  EXPECT_EQ(CalibrateFlatPort(truth, views, options).status,
            CalibrationStatus::kInvalidInput);  // has a port already
  EXPECT_EQ(CalibrateFlatPort(InAir(), {views[0], views[1]}, options).status,
            CalibrationStatus::kTooFewViews);
  options.initial_port.tilt_x_deg = 70.0;
  const RefractiveResult r = CalibrateFlatPort(InAir(), views, options);
  EXPECT_EQ(r.status, CalibrationStatus::kInvalidOptions);
  EXPECT_NE(r.message.find("tilt"), std::string::npos);
  options.initial_port = TruePort();
  options.initial_port.water_index = 1.6;
  EXPECT_EQ(CalibrateFlatPort(InAir(), views, options).status,
            CalibrationStatus::kInvalidOptions);
  // A view whose corners lie on one line has no start pose through the port.
  options.initial_port = TruePort();
  auto collinear = views;
  for (std::size_t i = 0; i < collinear[1].object_points_mm.size(); ++i)
    collinear[1].object_points_mm[i] = Eigen::Vector3d(10.0 * i, 0.0, 0.0);
  const RefractiveResult no_start = CalibrateFlatPort(InAir(), collinear, options);
  EXPECT_EQ(no_start.status, CalibrationStatus::kNoStartPose);
  EXPECT_STREQ(CalibrationStatusName(no_start.status), "no_start_pose");
  EXPECT_NE(no_start.message.find("no start pose"), std::string::npos)
      << no_start.message;
}

// A port at (almost) zero distance keeps the camera central: its best pinhole
// is as right at every range as at any. At 40 mm it is not: the error is largest close
// up.
TEST(CalibWater, PinholeApproximationByRange) {
  std::vector<double> ranges = {1000, 2000, 5000, 15000};
  CameraModel thin = InAir();
  thin.flat_port = TruePort();
  thin.flat_port->distance_mm = 1e-3;
  thin.flat_port->glass_thickness_mm = 0.0;
  const EquivalentPinhole central = FitEquivalentPinhole(thin);
  ASSERT_TRUE(central.ok) << central.message;
  EXPECT_NEAR(central.pinhole.fx_px / (InAir().fx_px * 1.337), 1.0, 0.01);
  EXPECT_GT(central.pinhole.distortion[0],
            InAir().distortion[0]);  // water adds pincushion
  const auto flat = PinholeErrorByRange(thin, central.pinhole, ranges, {});
  for (const auto& e : flat) {
    // The radtan polynomial's limit over a wide view (k3 held), not range.
    EXPECT_LT(e.rms_px, 0.6) << e.range_mm;
    EXPECT_NEAR(e.rms_px, flat.front().rms_px, 0.01)
        << e.range_mm;                             // no range dependence
    EXPECT_TRUE(std::isnan(e.position_error_mm));  // no layout given
  }
  CameraModel port = InAir();
  port.flat_port = TruePort();
  const EquivalentPinhole best = FitEquivalentPinhole(port);
  ASSERT_TRUE(best.ok) << best.message;
  std::vector<Eigen::Vector3d> ring;
  for (int i = 0; i < 8; ++i)
    ring.emplace_back(250.0 * std::cos(i * M_PI / 4), 250.0 * std::sin(i * M_PI / 4),
                      0.0);
  const auto by_range = PinholeErrorByRange(port, best.pinhole, ranges, ring);
  EXPECT_GT(by_range.front().rms_px,
            2.0 * std::min(by_range[1].rms_px, by_range[2].rms_px));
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

// A glass dome like the dome-port set's, the camera decentred by a few mm
// (mostly along the axis, which is what changes the focal length).
DomePort TrueDome() {
  DomePort d;
  d.inner_radius_mm = 43.5;
  d.outer_radius_mm = 47.3;
  d.glass_index = 1.495;
  d.water_index = 1.333;
  d.camera_offset_mm = {1.5, -1.0, 5.0};
  return d;
}

// The camera offset of rendered views through a dome is recovered within
// 4 sigma of its stated uncertainty, from a centred start, with the in-air
// intrinsics fixed; with the radii free (a 0.5 mm prior) they stay within
// their tolerance and the fit is no worse.
TEST(CalibWater, RecoversTheDomeOffsetFromRenderedViews) {
  CameraModel truth = InAir();
  truth.dome_port = TrueDome();
  // Close views (squares of 20 px and more): the decentring shows most
  // there, and cornerSubPix's 23 px window stays within a square.
  const auto views = WaterViews(truth, 14, 1.0, 300.0, 650.0);
  ASSERT_GE(views.size(), 12u);
  DomeRefractiveOptions options;
  options.initial_dome = TrueDome();
  options.initial_dome.camera_offset_mm.setZero();
  const RefractiveResult r = CalibrateDomePort(InAir(), views, options);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.parameter_sigma.size(), 6u);
  const Eigen::Vector3d& o = r.camera.dome_port->camera_offset_mm;
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT(r.parameter_sigma[k], 0.0) << k;
    EXPECT_LT(std::abs(o[k] - TrueDome().camera_offset_mm[k]),
              4.0 * r.parameter_sigma[k] + 0.05)
        << k << ": " << o[k] << " +- " << r.parameter_sigma[k];
  }
  EXPECT_EQ(r.parameter_sigma[3], 0.0);  // radii held
  EXPECT_LT(r.rms_px, 0.15);
  const CrossValidation cv = CrossValidateDomePort(InAir(), views, options, 3);
  ASSERT_TRUE(cv.ok) << cv.message;
  EXPECT_LT(cv.test_rms_px_all, 1.5 * cv.train_rms_px_all);
  options.radius_tolerance_mm = 0.5;
  const RefractiveResult free_radii = CalibrateDomePort(InAir(), views, options);
  ASSERT_TRUE(free_radii.ok()) << free_radii.message;
  EXPECT_LE(std::abs(free_radii.camera.dome_port->inner_radius_mm - 43.5), 0.5);
  EXPECT_LE(std::abs(free_radii.camera.dome_port->outer_radius_mm - 47.3), 0.5);
  EXPECT_GT(free_radii.parameter_sigma[3], 0.0);
  EXPECT_LE(free_radii.rms_px, r.rms_px + 1e-9);
  // The in-air camera alone does not fit these views: the dome's effect is
  // well above the corner noise.
  const PosedViews unchanged = PoseViewsWithCamera(InAir(), views);
  ASSERT_TRUE(unchanged.ok) << unchanged.message;
  EXPECT_GT(unchanged.rms_px, 2.0 * r.rms_px);
}

TEST(CalibWater, DomeBadInputGetsAStatus) {
  CameraModel truth = InAir();
  truth.dome_port = TrueDome();
  const auto views = WaterViews(truth, 4, 0.0);
  ASSERT_GE(views.size(), 3u);
  DomeRefractiveOptions options;
  options.initial_dome = TrueDome();
  EXPECT_EQ(CalibrateDomePort(truth, views, options).status,
            CalibrationStatus::kInvalidInput);  // has a port already
  EXPECT_EQ(CalibrateDomePort(InAir(), {views[0], views[1]}, options).status,
            CalibrationStatus::kTooFewViews);
  options.radius_tolerance_mm = 2.0;  // more than half the 3.8 mm shell
  RefractiveResult r = CalibrateDomePort(InAir(), views, options);
  EXPECT_EQ(r.status, CalibrationStatus::kInvalidOptions);
  EXPECT_NE(r.message.find("radius_tolerance_mm"), std::string::npos) << r.message;
  options.radius_tolerance_mm = 0.0;
  // One rule for the offset, |offset| below 0.9 of the inner radius: a start
  // that keeps it is taken (it once failed a box of half the radius per
  // axis), one that breaks it is refused by name.
  const double inner = options.initial_dome.inner_radius_mm;
  options.initial_dome.camera_offset_mm = {0.0, 0.0, 0.85 * inner};
  r = CalibrateDomePort(InAir(), views, options);
  EXPECT_NE(r.status, CalibrationStatus::kInvalidOptions) << r.message;
  options.initial_dome.camera_offset_mm = {0.5 * inner, 0.5 * inner, 0.5 * inner};
  r = CalibrateDomePort(InAir(), views, options);
  EXPECT_NE(r.status, CalibrationStatus::kInvalidOptions) << r.message;
  options.initial_dome.camera_offset_mm = {0.0, 0.0, 0.95 * inner};
  r = CalibrateDomePort(InAir(), views, options);
  EXPECT_EQ(r.status, CalibrationStatus::kInvalidOptions);
  EXPECT_NE(r.message.find("camera_offset_mm"), std::string::npos) << r.message;
  options.initial_dome = TrueDome();
  options.initial_dome.outer_radius_mm = 40.0;
  EXPECT_EQ(CalibrateDomePort(InAir(), views, options).status,
            CalibrationStatus::kInvalidOptions);
}

// A centred dome's best pinhole is the in-air camera itself; a decentred
// one's error depends on range, and a pinhole fitted far is wrong close up.
TEST(CalibWater, DomePinholeApproximationByRange) {
  const std::vector<double> ranges = {300, 1000, 3000, 10000};
  CameraModel centred = InAir();
  centred.dome_port = TrueDome();
  centred.dome_port->camera_offset_mm.setZero();
  const EquivalentPinhole same = FitEquivalentPinhole(centred);
  ASSERT_TRUE(same.ok) << same.message;
  EXPECT_LT(same.rms_px, 1e-6);
  EXPECT_NEAR(same.pinhole.fx_px, InAir().fx_px, 1e-6);
  EXPECT_NEAR(same.pinhole.distortion[0], InAir().distortion[0], 1e-8);
  CameraModel decentred = InAir();
  decentred.dome_port = TrueDome();
  EquivalentPinholeOptions far;
  far.min_range_mm = 3000.0;
  far.max_range_mm = 10000.0;
  const EquivalentPinhole best = FitEquivalentPinhole(decentred, far);
  ASSERT_TRUE(best.ok) << best.message;
  EXPECT_GT(best.pinhole.fx_px,
            InAir().fx_px);  // in front of the centre: a longer focal length
  const auto by_range = PinholeErrorByRange(decentred, best.pinhole, ranges, {});
  // Close up the decentring's error; far, the floor of a radtan model of a
  // laterally decentred dome (about 0.25 px here).
  EXPECT_GT(by_range.front().rms_px, 3.0 * by_range.back().rms_px);
  EXPECT_GT(by_range.front().rms_px, 0.5);
}

}  // namespace
}  // namespace dockbench::calib

namespace dockbench::calib {
namespace {

using test_data::SharedData;

TEST(CalibWaterRealData, Laser3dAllThreeModels) {
  const std::string air = SharedData("laser3d-air"), water = SharedData("laser3d-water");
  if (air.empty() || water.empty())
    GTEST_SKIP() << "DOCKBENCH_SHARED_DATA/laser3d-* not available";
  CalibrationTarget board;
  board.cols = 6;
  board.rows = 5;
  board.square_mm = 33.8;
  CalibrationOptions fix_k3;
  fix_k3.fix_k3 = true;
  const CalibrationResult a =
      CalibrateCamera(test_data::ViewsWithTarget(air, board), 648, 486, fix_k3);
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
  const ProjectionDifference h =
      CompareProjectionsAligned(ScaledFocalPinhole(a.camera, 1.333), w.camera);
  ASSERT_GT(p.compared, 0);
  EXPECT_LT(p.rms_px, 0.5 * h.rms_px) << p.rms_px << " vs " << h.rms_px;
  EXPECT_NEAR(predicted.pinhole.fx_px / w.camera.fx_px, 1.0, 0.01);
}

TEST(CalibWaterRealData, DomePortAirAndWater) {
  const std::string air = SharedData("dome-port/air"),
                    water = SharedData("dome-port/water");
  if (air.empty() || water.empty())
    GTEST_SKIP() << "DOCKBENCH_SHARED_DATA/dome-port not available";
  CalibrationTarget board;
  board.cols = 8;
  board.rows = 6;
  board.square_mm = 30.0;
  CalibrationOptions fix_k3;  // the source's plumb_bob calibrations have k3 = 0
  fix_k3.fix_k3 = true;
  const auto air_views = test_data::ViewsWithTarget(air, board);
  ASSERT_EQ(air_views.size(), 22u);
  const CalibrationResult a = CalibrateCamera(air_views, 1440, 1080, fix_k3);
  ASSERT_TRUE(a.ok()) << a.message;
  EXPECT_LT(a.rms_px, 0.27);
  EXPECT_NEAR(a.camera.fx_px / 2424.66, 1.0, 0.01);  // the source's, from all 109 views
  const auto water_views = test_data::ViewsWithTarget(water, board);
  ASSERT_EQ(water_views.size(), 25u);
  const CalibrationResult w = CalibrateCamera(water_views, 1440, 1080, fix_k3);
  ASSERT_TRUE(w.ok()) << w.message;
  EXPECT_NEAR(w.camera.fx_px / 2509.69, 1.0, 0.01);
  EXPECT_NEAR(w.camera.cy_px - a.camera.cy_px, -32.0, 8.0);  // the source's shift of cy
  DomeRefractiveOptions options;
  options.initial_dome.inner_radius_mm = 43.552;
  options.initial_dome.outer_radius_mm = 47.302;
  options.initial_dome.glass_index = 1.495;
  options.initial_dome.water_index = 1.333;
  const RefractiveResult d = CalibrateDomePort(a.camera, water_views, options);
  ASSERT_TRUE(d.ok()) << d.message;
  // About 5 mm off the centre, in front of it: the in-water pinhole's longer
  // focal length says so (a camera behind the centre would shorten it).
  const Eigen::Vector3d& o = d.camera.dome_port->camera_offset_mm;
  EXPECT_NEAR(o.z(), 5.1, 1.0);
  EXPECT_LT(std::hypot(o.x(), o.y()), 3.0);
  EXPECT_LT(d.rms_px, 0.25);
  // Held out, three parameters on the in-air intrinsics do as well as nine
  // re-calibrated ones.
  const CrossValidation dcv = CrossValidateDomePort(a.camera, water_views, options, 5);
  const CrossValidation pcv =
      CrossValidateCalibration(water_views, 1440, 1080, fix_k3, 5);
  ASSERT_TRUE(dcv.ok && pcv.ok) << dcv.message << pcv.message;
  EXPECT_LE(dcv.test_rms_px_all, 1.01 * pcv.test_rms_px_all)
      << dcv.test_rms_px_all << " vs " << pcv.test_rms_px_all;
  // The pinhole predicted from air + dome + the fitted offset fits the water
  // views far better than the in-air intrinsics unchanged.
  EquivalentPinholeOptions near;
  near.min_range_mm = 500.0;
  near.max_range_mm = 1500.0;
  near.fix_k3 = true;
  const EquivalentPinhole predicted = FitEquivalentPinhole(d.camera, near);
  ASSERT_TRUE(predicted.ok) << predicted.message;
  const PosedViews with_prediction = PoseViewsWithCamera(predicted.pinhole, water_views);
  const PosedViews unchanged = PoseViewsWithCamera(a.camera, water_views);
  ASSERT_TRUE(with_prediction.ok && unchanged.ok);
  EXPECT_LT(with_prediction.rms_px, 0.9 * unchanged.rms_px)
      << with_prediction.rms_px << " vs " << unchanged.rms_px;
}

}  // namespace
// The verdict on two fitted models: a port model clearly worse than the
// pinhole (the real dome views with a flat-port file: 0.986 against 0.222 px)
// warns; a near tie names the better one without a warning.
TEST(CalibWater, AClearlyWorsePortModelIsSaid) {
  WaterReportInput in;
  EXPECT_TRUE(JudgeWaterModels(in).text.empty());  // one model or none: nothing to judge
  in.pinhole.emplace();
  in.pinhole->result.rms_px = 0.222;
  in.refractive.emplace();
  in.refractive->rms_px = 0.986;
  in.refractive->camera.flat_port = FlatPort{};
  WaterModelVerdict v = JudgeWaterModels(in);
  EXPECT_TRUE(v.warn);
  EXPECT_NE(
      v.text.find("holds the flat-port model; the RMS favours the pinhole (0.9860 px "
                  "against the pinhole's 0.2220 px): the port model fits clearly worse"),
      std::string::npos)
      << v.text;
  in.refractive->rms_px = 0.24;  // within 1.2x and 0.05 px
  v = JudgeWaterModels(in);
  EXPECT_FALSE(v.warn);
  EXPECT_NE(v.text.find("the RMS favours the pinhole"), std::string::npos) << v.text;
  // Held-out RMS decides when both models have it.
  in.pinhole->cross_validation = CrossValidation{};
  in.pinhole->cross_validation->ok = true;
  in.pinhole->cross_validation->test_rms_px_all = 0.31;
  in.refractive_cv = CrossValidation{};
  in.refractive_cv->ok = true;
  in.refractive_cv->test_rms_px_all = 0.30;
  v = JudgeWaterModels(in);
  EXPECT_FALSE(v.warn);
  EXPECT_NE(v.text.find("the held-out RMS favours the flat-port model"),
            std::string::npos)
      << v.text;
}

}  // namespace dockbench::calib

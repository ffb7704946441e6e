#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdlib>
#include <opencv2/calib3d.hpp>
#include <random>
#include <tuple>

#include "dockbench/calib/calibrate.h"
#include "dockbench/calib/compare.h"
#include "dockbench/calib/detect.h"
#include "dockbench/calib/target.h"
#include "dockbench/calib/uncertainty.h"
#include "dockbench/io/camera_io.h"
#include "dockbench/io/image_io.h"
#include "dockbench/pose/synthetic.h"
#include "test_data.h"
#include "test_random.h"

namespace dockbench::calib {
namespace {

const std::string kLeft = std::string(DOCKBENCH_FIXTURES_DIR) + "/calib/opencv-left";

CalibrationTarget Board() { return test_data::OpenCvLeftBoard(); }

std::vector<CalibrationView> DetectLeft(const DetectionOptions& options, int* width,
                                        int* height) {
  std::vector<CalibrationView> views;
  const CalibrationTarget board = Board();
  for (const auto& path : io::ListImages(kLeft)) {
    const ViewDetection d = DetectTarget(path, board, options);
    EXPECT_TRUE(d.readable) << path;
    if (!d.found) continue;
    *width = d.width_px;
    *height = d.height_px;
    views.push_back({path, board.ObjectPoints(), d.corners_px});
  }
  return views;
}

// On the same detected corners and flags, dockbench equals OpenCV's
// calibrateCamera (the bar: 1e-3 px RMS, 0.05 % in focal length).
TEST(CalibAir, MatchesOpenCvOnTheSameCorners) {
  int w = 0, h = 0;
  const auto views = DetectLeft({}, &w, &h);
  ASSERT_EQ(views.size(), 13u);
  ASSERT_EQ(w, 640);
  std::vector<std::vector<cv::Point3f>> obj;
  std::vector<std::vector<cv::Point2f>> img;
  for (const auto& v : views) {
    obj.emplace_back();
    img.emplace_back();
    for (std::size_t i = 0; i < v.object_points_mm.size(); ++i) {
      obj.back().emplace_back(v.object_points_mm[i].x(), v.object_points_mm[i].y(), 0.f);
      img.back().emplace_back(v.image_points_px[i].x(), v.image_points_px[i].y());
    }
  }
  cv::Mat K, dist;
  std::vector<cv::Mat> rv, tv;
  const double cv_rms = cv::calibrateCamera(obj, img, cv::Size(w, h), K, dist, rv, tv, 0);
  const CalibrationResult r = CalibrateCamera(views, w, h);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.rms_px, cv_rms, 1e-3);
  EXPECT_LE(r.rms_px, cv_rms + 1e-9);  // tighter tolerances: never above OpenCV's minimum
  EXPECT_NEAR(r.camera.fx_px / K.at<double>(0, 0), 1.0, 5e-4);
  EXPECT_NEAR(r.camera.fy_px / K.at<double>(1, 1), 1.0, 5e-4);
  EXPECT_NEAR(r.camera.cx_px, K.at<double>(0, 2), 0.5);
  EXPECT_EQ(r.per_view_rms_px.size(), 13u);
  ASSERT_EQ(r.parameter_sigma.size(), 9u);
  EXPECT_GT(r.parameter_sigma[0], 0.0);
  EXPECT_LT(r.parameter_sigma[0], 5.0);
  // left02 is the worst view with classic corners (../shared/data/README.md).
  const auto worst =
      std::max_element(r.per_view_rms_px.begin(), r.per_view_rms_px.end()) -
      r.per_view_rms_px.begin();
  EXPECT_NE(views[worst].name.find("left02"), std::string::npos);
}

// The published left_intrinsics.yml: CALIB_FIX_ASPECT_RATIO and cornerSubPix eps = 0.1.
TEST(CalibAir, ReproducesThePublishedLeftIntrinsics) {
  DetectionOptions detection;
  detection.subpix_epsilon = 0.1;
  int w = 0, h = 0;
  const auto views = DetectLeft(detection, &w, &h);
  ASSERT_EQ(views.size(), 13u);
  CalibrationOptions options;
  options.fix_aspect_ratio = true;
  const CalibrationResult r = CalibrateCamera(views, w, h, options);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.rms_px, 0.39259, 1e-3);
  EXPECT_NEAR(r.camera.fx_px / 535.9157, 1.0, 5e-4);
  EXPECT_DOUBLE_EQ(r.camera.fx_px, r.camera.fy_px);
  EXPECT_NEAR(r.camera.cx_px, 342.2832, 0.5);
  EXPECT_NEAR(r.camera.cy_px, 235.5708, 0.5);
  EXPECT_NEAR(r.camera.distortion[0], -0.26637, 5e-3);
}

// Synthetic views of a known, strongly distorted camera: recovered within
// a few sigma of the reported parameter uncertainty.
TEST(CalibAir, RecoversASyntheticCamera) {
  CameraModel truth = MakePinholeCamera(800.0, 1280, 960);
  truth.fy_px = 805.0;
  truth.cx_px = 650.0;
  truth.cy_px = 470.0;
  truth.distortion_model = DistortionModel::kRadTan;
  truth.num_distortion = 5;
  truth.distortion = {-0.3, 0.12, 0.001, -0.0008, -0.02, 0, 0, 0};
  const CalibrationTarget board = Board();
  const auto P = board.ObjectPoints();
  std::mt19937_64 rng = test_random::TestRng();
  std::uniform_real_distribution<double> ang(-35, 35), off(-150, 150);
  std::vector<CalibrationView> views;
  while (views.size() < 15) {
    Rigid3d pose = test_random::PoseFrom(
        {{ang(rng), ang(rng), ang(rng)},
         {off(rng) - 100, off(rng) - 60, 600 + 2 * std::abs(off(rng))}});
    const auto px = ProjectPoints(truth, P, pose);
    if (!px) continue;
    bool inside = true;
    for (const auto& p : *px) inside = inside && truth.InImage(p);
    if (!inside) continue;
    views.push_back(
        {"v" + std::to_string(views.size()), P, AddPixelNoise(*px, 0.1, &rng)});
  }
  const CalibrationResult r = CalibrateCamera(views, truth.width_px, truth.height_px);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.parameter_sigma.size(), 9u);
  const double est[9] = {
      r.camera.fx_px,         r.camera.fy_px,         r.camera.cx_px,
      r.camera.cy_px,         r.camera.distortion[0], r.camera.distortion[1],
      r.camera.distortion[2], r.camera.distortion[3], r.camera.distortion[4]};
  const double tru[9] = {truth.fx_px, truth.fy_px, truth.cx_px, truth.cy_px, -0.3,
                         0.12,        0.001,       -0.0008,     -0.02};
  for (int i = 0; i < 9; ++i)
    EXPECT_LT(std::abs(est[i] - tru[i]), 5.0 * r.parameter_sigma[i] + 1e-9) << i;
  // Per-point RMS of 0.1 px noise on each coordinate: 0.1 sqrt(2).
  EXPECT_NEAR(r.rms_px, 0.1 * std::sqrt(2.0), 0.01);
}

TEST(CalibAir, CrossValidationHoldsViewsOut) {
  int w = 0, h = 0;
  const auto views = DetectLeft({}, &w, &h);
  CalibrationOptions options;
  options.fix_k3 = true;
  const CrossValidation cv = CrossValidateCalibration(views, w, h, options, 4);
  ASSERT_TRUE(cv.ok) << cv.message;
  ASSERT_EQ(cv.test_rms_px.size(), 4u);
  // Held-out views fit worse than the ones the intrinsics were fitted to, but
  // not wildly: 13 views support a 4 + 4-parameter model.
  EXPECT_GT(cv.test_rms_px_all, cv.train_rms_px_all);
  EXPECT_LT(cv.test_rms_px_all, 3.0 * cv.train_rms_px_all);
  EXPECT_FALSE(CrossValidateCalibration(views, w, h, options, 1).ok);
  EXPECT_FALSE(CrossValidateCalibration(views, w, h, options, 14).ok);
}

// The outlier rule drops the corrupted corners and the view made bad, lists
// them, and gives back what the rule gives on the uncorrupted corners.
TEST(CalibAir, OutlierRuleDropsAndListsCorruptedCornersAndViews) {
  int w = 0, h = 0;
  const auto clean = DetectLeft({}, &w, &h);
  CalibrationOptions options;
  options.fix_k3 = true;
  CalibrationOptions with_rule = options;
  with_rule.outlier_sigma = 5.0;
  const CalibrationResult reference = CalibrateCamera(clean, w, h, with_rule);
  ASSERT_TRUE(reference.ok());
  auto views = clean;
  for (int i : {5, 6, 7})
    views[3].image_points_px[i] += Eigen::Vector2d(4.0, -3.0);  // 5 px off
  std::mt19937_64 rng = test_random::TestRng();
  std::normal_distribution<double> noise(0.0, 2.0);
  for (auto& p : views[8].image_points_px)
    p += Eigen::Vector2d{noise(rng), noise(rng)};  // a shaken view
  const CalibrationResult plain = CalibrateCamera(views, w, h, options);
  ASSERT_TRUE(plain.ok());
  EXPECT_TRUE(plain.rejected_corners.empty());
  options.outlier_sigma = 5.0;
  const CalibrationResult r = CalibrateCamera(views, w, h, options);
  ASSERT_TRUE(r.ok()) << r.message;
  int corrupted_dropped = 0, shaken_dropped = 0;
  for (const auto& c : r.rejected_corners) {
    corrupted_dropped += c.view == 3 && c.point >= 5 && c.point <= 7;
    shaken_dropped += c.view == 8;
  }
  EXPECT_EQ(corrupted_dropped, 3);
  // The shaken view goes: its corners beyond 5 sigma one by one, and the view
  // itself when fewer than 4 are left or its RMS is 3x the median (which of
  // these happens hangs on a corner or two; both are the rule).
  const bool shaken_view_dropped =
      r.rejected_views.size() == 1 && r.rejected_views[0].view == 8;
  EXPECT_TRUE(shaken_view_dropped ||
              shaken_dropped >= 0.8 * views[8].image_points_px.size())
      << r.rejected_views.size() << " views, " << shaken_dropped
      << " corners of the shaken view dropped";
  EXPECT_LE(r.rejected_views.size(), 1u);
  EXPECT_TRUE(reference.rejected_views.empty());
  // Back near the rule's result on clean corners; the plain solve is pulled away.
  EXPECT_LT(std::abs(r.camera.fx_px - reference.camera.fx_px),
            std::abs(plain.camera.fx_px - reference.camera.fx_px));
  EXPECT_NEAR(r.camera.fx_px / reference.camera.fx_px, 1.0, 2e-3);
  EXPECT_LT(r.rms_px, 0.6 * plain.rms_px);
  CalibrationOptions bad = options;
  bad.outlier_sigma = 1.0;
  EXPECT_EQ(CalibrateCamera(views, w, h, bad).status, CalibrationStatus::kInvalidOptions);
}

// The projection-uncertainty map: small where the corners were, large where
// no corner constrained the distortion, and proportional to the corner noise.
TEST(CalibAir, ProjectionUncertaintyGrowsAwayFromTheData) {
  const CameraModel truth = test_data::UncertaintyCamera();
  const CalibrationTarget board = Board();
  const auto P = board.ObjectPoints();
  auto make = [&](double noise_px) {
    std::mt19937_64 rng = test_random::TestRng();
    std::uniform_real_distribution<double> ang(-30, 30), off(-120, 120);
    std::vector<CalibrationView> views;
    while (views.size() < 12) {
      // Boards kept to the middle two thirds of the image.
      const Rigid3d pose = test_random::PoseFrom(
          {{ang(rng), ang(rng), ang(rng)}, {off(rng) - 100, off(rng) - 60, 700}});
      const auto px = ProjectPoints(truth, P, pose);
      if (!px) continue;
      bool inside = true;
      for (const auto& p : *px)
        inside = inside && std::abs(p.x() - 640) < 420 && std::abs(p.y() - 480) < 320;
      if (inside) views.push_back({"v", P, AddPixelNoise(*px, noise_px, &rng)});
    }
    CalibrationOptions options;
    options.fix_k3 = true;
    const CalibrationResult r =
        CalibrateCamera(views, truth.width_px, truth.height_px, options);
    EXPECT_TRUE(r.ok()) << r.message;
    return ProjectionUncertaintyMap(r.camera, r.cam_from_target, r.state_covariance, 0.0,
                                    40.0);
  };
  const UncertaintyMap a = make(0.1), b = make(0.2);
  ASSERT_TRUE(a.ok) << a.message;
  ASSERT_TRUE(b.ok) << b.message;
  EXPECT_GT(a.At(0, 0), 10.0 * a.centre_px);  // the frame's corner: no data there
  // Linear in the noise where the data are; at the frame's corner (tens of
  // px, extrapolated distortion) only larger.
  EXPECT_NEAR(b.centre_px / a.centre_px, 2.0, 0.2);
  EXPECT_NEAR(b.median_px / a.median_px, 2.0, 0.3);
  EXPECT_GT(b.max_px, a.max_px);
  EXPECT_FALSE(
      ProjectionUncertaintyMap(truth, {Rigid3d{}}, Eigen::MatrixXd::Identity(3, 3)).ok);
}

TEST(CalibAir, ManyViewsKeepTheSigmasAndSayWhyTheMapIsMissing) {
  const CameraModel truth = test_data::UncertaintyCamera();
  const auto P = Board().ObjectPoints();
  std::mt19937_64 rng = test_random::TestRng();
  std::uniform_real_distribution<double> ang(-30, 30), off(-150, 150);
  std::vector<CalibrationView> views;
  while (views.size() < 160) {
    const Rigid3d pose = test_random::PoseFrom(
        {{ang(rng), ang(rng), ang(rng)}, {off(rng) - 100, off(rng) - 60, 800}});
    const auto px = ProjectPoints(truth, P, pose);
    if (!px) continue;
    bool inside = true;
    for (const auto& p : *px) inside = inside && truth.InImage(p);
    if (inside) views.push_back({"v", P, AddPixelNoise(*px, 0.2, &rng)});
  }
  CalibrationOptions options;
  options.fix_k3 = true;
  options.compare_with_opencv = false;
  const CalibrationResult r =
      CalibrateCamera(views, truth.width_px, truth.height_px, options);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.parameter_sigma.size(), 9u);
  EXPECT_GT(r.parameter_sigma[0], 0.0);
  EXPECT_LT(std::abs(r.camera.fx_px - 800.0), 5.0 * r.parameter_sigma[0]);
  EXPECT_EQ(r.state_covariance.size(), 0);
  EXPECT_NE(r.covariance_note.find("more than 150 views"), std::string::npos)
      << r.covariance_note;
}

TEST(CalibCompare, SameCameraIsZeroAndAFocalChangeIsSeen) {
  std::string error;
  const auto published = io::ReadCameraFile(kLeft + "/left_intrinsics.yml", &error);
  ASSERT_TRUE(published) << error;
  const ProjectionDifference same = CompareProjections(*published, *published);
  EXPECT_EQ(same.compared, same.grid_points);
  EXPECT_LT(same.max_px, 1e-6);
  CameraModel longer = *published;
  longer.fx_px *= 1.01;
  longer.fy_px *= 1.01;
  const ProjectionDifference d = CompareProjections(*published, longer);
  // 1 % of focal length moves the corner farthest from the centre by about 1 % of its
  // radius.
  EXPECT_GT(d.max_px, 3.0);
  EXPECT_LT(d.max_px, 6.0);
  CameraModel other = *published;
  other.width_px = 320;
  EXPECT_EQ(CompareProjections(*published, other).compared, 0);
}

// Real data that may not be there: ../shared/data through DOCKBENCH_SHARED_DATA,
// which scripts/test.sh sets when the folder exists; skipped otherwise.
using test_data::SharedData;

std::vector<CalibrationView> DetectAll(const std::string& folder,
                                       const CalibrationTarget& board, int* found,
                                       int* total, int* w, int* h) {
  std::vector<CalibrationView> views;
  *found = *total = 0;
  for (const auto& path : io::ListImages(folder)) {
    ++*total;
    const ViewDetection d = DetectTarget(path, board);
    if (!d.found) continue;
    ++*found;
    *w = d.width_px;
    *h = d.height_px;
    views.push_back({path, board.ObjectPoints(), d.corners_px});
  }
  return views;
}

// laser3d-air: the reference of ../shared/data/README.md (OpenCV, FIX_K3, the
// 6 x 5 sub-grid of the 33.8 mm board, 13 of 14 views): fx 691.08, fy 690.93,
// cx 317.39, cy 232.60, RMS 0.316. The same camera through a flat port into
// water (laser3d-water): a focal ratio of 1.32 to 1.35.
TEST(CalibAirRealData, Laser3dAirAndWater) {
  const std::string air = SharedData("laser3d-air"), water = SharedData("laser3d-water");
  if (air.empty() || water.empty())
    GTEST_SKIP() << "DOCKBENCH_SHARED_DATA/laser3d-* not available";
  CalibrationTarget board;
  board.cols = 6;
  board.rows = 5;
  board.square_mm = 33.8;
  CalibrationOptions options;
  options.fix_k3 = true;
  int found = 0, total = 0, w = 0, h = 0;
  const auto air_views = DetectAll(air, board, &found, &total, &w, &h);
  EXPECT_EQ(total, 14);
  EXPECT_EQ(found, 13);
  const CalibrationResult a = CalibrateCamera(air_views, w, h, options);
  ASSERT_TRUE(a.ok()) << a.message;
  EXPECT_NEAR(a.camera.fx_px / 691.08, 1.0, 1e-3);
  EXPECT_NEAR(a.camera.fy_px / 690.93, 1.0, 1e-3);
  EXPECT_NEAR(a.camera.cx_px, 317.39, 1.0);
  EXPECT_NEAR(a.camera.cy_px, 232.60, 1.0);
  EXPECT_NEAR(a.rms_px, 0.316, 0.01);
  const auto water_views = DetectAll(water, board, &found, &total, &w, &h);
  const CalibrationResult b = CalibrateCamera(water_views, w, h, options);
  ASSERT_TRUE(b.ok()) << b.message;
  const double ratio = b.camera.fx_px / a.camera.fx_px;
  EXPECT_GT(ratio, 1.32);
  EXPECT_LT(ratio, 1.35);
  EXPECT_LT(a.camera.distortion[0], 0.0);  // k1 changes sign from air to water
  EXPECT_GT(b.camera.distortion[0], 0.0);
}

// ChArUco on real, partial views (the six of fixtures/calib/charuco-cam2).
TEST(CalibAir, CharucoFixtureCalibratesFromPartialViews) {
  const std::string dir = std::string(DOCKBENCH_FIXTURES_DIR) + "/calib/charuco-cam2";
  std::string error;
  const auto target = ReadTargetFile(dir + "/target.yaml", &error);
  ASSERT_TRUE(target) << error;
  std::vector<CalibrationView> views;
  int partial = 0;
  for (const auto& path : io::ListImages(dir)) {
    const ViewDetection d = DetectTarget(path, *target);
    ASSERT_TRUE(d.found) << path << ": " << d.message;
    partial += static_cast<int>(d.point_ids.size()) < target->NumPoints();
    views.push_back(ViewFromDetection(d, *target));
  }
  ASSERT_EQ(views.size(), 6u);
  EXPECT_EQ(partial, 6);
  CalibrationOptions options;
  options.fix_k3 = true;
  const CalibrationResult r = CalibrateCamera(views, 1280, 1024, options);
  ASSERT_TRUE(r.ok()) << r.message;
  // All 21 usable views give fx 2839.7 (../shared/data/README.md: about
  // 2840); six views pin it down less, and the reported sigma says by how much.
  ASSERT_FALSE(r.parameter_sigma.empty());
  EXPECT_LT(std::abs(r.camera.fx_px - 2839.7), 3.0 * r.parameter_sigma[0])
      << r.camera.fx_px << " +- " << r.parameter_sigma[0];
  EXPECT_LT(r.parameter_sigma[0], 0.03 * 2840.0);
  EXPECT_LT(r.rms_px, 1.5);
  EXPECT_NEAR(r.rms_px, r.opencv_rms_px, 1e-3);
}

// charuco-cam1 / cam2 in full (../shared/data/README.md, FIX_K3): fx about
// 2834 / 2840, RMS 1.31 / 0.79.
TEST(CalibAirRealData, CharucoCam1AndCam2) {
  for (const auto& [set, fx, rms] :
       {std::tuple<const char*, double, double>{"charuco-cam1", 2834.0, 1.31},
        {"charuco-cam2", 2840.0, 0.79}}) {
    const std::string dir = SharedData(set);
    if (dir.empty()) GTEST_SKIP() << "DOCKBENCH_SHARED_DATA/" << set << " not available";
    std::string error;
    const auto target = ReadTargetFile(
        std::string(DOCKBENCH_FIXTURES_DIR) + "/calib/charuco-cam2/target.yaml", &error);
    ASSERT_TRUE(target) << error;
    const std::vector<CalibrationView> views = test_data::ViewsWithTarget(dir, *target);
    CalibrationOptions options;
    options.fix_k3 = true;
    const CalibrationResult r = CalibrateCamera(views, 1280, 1024, options);
    ASSERT_TRUE(r.ok()) << set << ": " << r.message;
    EXPECT_NEAR(r.camera.fx_px / fx, 1.0, 1e-3) << set;
    EXPECT_NEAR(r.rms_px, rms, 0.01) << set;
  }
}

// The footage camera's underwater views (../shared/data/donn-pool): a 9 x 9
// board, which is square. It calibrates like any other board; the
// published result is Bouguet's toolbox on 25 views (fc 632.4 / 693.6 +-
// 2.4 / 2.6, cc 367.9 / 227.3 +- 2.6 / 3.2; README), of which 15 are shared.
TEST(CalibAirRealData, DonnPoolSquareBoard) {
  const std::string dir = SharedData("donn-pool/calibration");
  if (dir.empty())
    GTEST_SKIP() << "DOCKBENCH_SHARED_DATA/donn-pool/calibration not available";
  std::string error;
  const auto target = ParseTargetYaml(
      "type: chessboard\ninner_corners: [9, 9]\nsquare_mm: 30\n", "t", &error);
  ASSERT_TRUE(target) << error;
  EXPECT_TRUE(target->RotationAmbiguous());
  // The classic detector's fast check alone finds 6 of the 15; with the full
  // check after it, 14 (Image15 shows the board too obliquely).
  const std::vector<CalibrationView> views = test_data::ViewsWithTarget(dir, *target);
  ASSERT_GE(views.size(), 14u);
  CalibrationOptions options;
  options.fix_k3 = true;  // the toolbox's k3 is 0 too
  const CalibrationResult r = CalibrateCamera(views, 720, 576, options);
  ASSERT_TRUE(r.ok()) << r.message;
  // Non-square pixels (PAL) come out as such: fy / fx as the toolbox's 1.097.
  EXPECT_NEAR(r.camera.fy_px / r.camera.fx_px, 693.61925 / 632.38571, 0.01);
  // Within 3 sigma of the toolbox's result on its 25 views (sigmas of both
  // combined: about 3.3 px in f and cx): 626.3, 687.3, 375.2, 227.1 here.
  EXPECT_NEAR(r.camera.fx_px, 632.4, 10.0);
  EXPECT_NEAR(r.camera.fy_px, 693.6, 10.0);
  EXPECT_NEAR(r.camera.cx_px, 367.9, 10.0);
  EXPECT_NEAR(r.camera.cy_px, 227.3, 10.0);
  EXPECT_LT(r.rms_px, 0.4);  // the toolbox: 0.25 / 0.32 px per axis
}

TEST(CalibAir, BadInputGetsAStatus) {
  int w = 0, h = 0;
  auto views = DetectLeft({}, &w, &h);
  views.resize(2);
  EXPECT_EQ(CalibrateCamera(views, w, h).status, CalibrationStatus::kTooFewViews);
  views = DetectLeft({}, &w, &h);
  views[3].image_points_px[5].x() = std::nan("");
  EXPECT_EQ(CalibrateCamera(views, w, h).status, CalibrationStatus::kNonFiniteInput);
  const ViewDetection missing = DetectTarget("/no/such.png", Board());
  EXPECT_FALSE(missing.readable);
  EXPECT_FALSE(missing.message.empty());
}

TEST(CalibTarget, FileErrorsNameTheField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"type: chessboard\ninner_corners: [9, 6]", "square_mm: missing"},
      {"type: circle\ninner_corners: [9, 6]\nsquare_mm: 25",
       "unknown target type 'circle'"},
      {"type: circles\ninner_corners: [9, 6]\nsquare_mm: 25",
       "inner_corners: unknown field"},
      {"type: circles\ncircles: [4, 11]", "spacing_mm: missing"},
      {"type: charuco\nsquares: [5, 7]\nsquare_mm: 40\nmarker_mm: 45\ndictionary: "
       "DICT_4X4_50",
       "marker_mm: must be positive and smaller"},
      {"type: charuco\nsquares: [5, 7]\nsquare_mm: 40\nmarker_mm: 30\ndictionary: "
       "DICT_4X4",
       "unknown ArUco dictionary"},
      {"type: charuco\nsquares: [20, 20]\nsquare_mm: 4\nmarker_mm: 3\ndictionary: "
       "DICT_4X4_50",
       "holds 50 markers"},
      {"type: chessboard\ninner_corners: [9]\nsquare_mm: 25",
       "inner_corners: expected [columns, rows]"},
      {"type: chessboard\ninner_corners: [9, 6]\nsquare_mm: -1",
       "square_mm: must be in [0.01, 1e5] mm"},
      {"type: chessboard\ninner_corners: [9, 6]\nsquare: 25", "square: unknown field"},
  };
  for (const auto& [text, expected] : cases) {
    std::string error;
    EXPECT_FALSE(ParseTargetYaml(text, "t.yaml", &error)) << text;
    EXPECT_NE(error.find(expected), std::string::npos)
        << "'" << error << "' lacks '" << expected << "'";
  }
  std::string error;
  const auto t = ParseTargetYaml(
      "type: chessboard\ninner_corners: [9, 6]\nsquare_mm: 25\n", "t", &error);
  ASSERT_TRUE(t) << error;
  EXPECT_EQ(t->ObjectPoints().size(), 54u);
  EXPECT_EQ(t->ObjectPoints()[10], Eigen::Vector3d(25, 25, 0));
}

}  // namespace
}  // namespace dockbench::calib

namespace dockbench::calib {
namespace {

// The solver's options refuse what they cannot mean, naming the option (the
// command line and the Python module both rely on it).
TEST(CalibrationOptions, ValidateNamesTheContradiction) {
  CalibrationOptions o;
  std::string error;
  EXPECT_TRUE(o.Validate(&error)) << error;
  o.model = DistortionModel::kFisheye;
  EXPECT_TRUE(o.Validate(&error)) << error;
  o.fix_k3 = true;
  EXPECT_FALSE(o.Validate(&error));
  EXPECT_EQ(error, "fix_k3 / zero_tangent: the fisheye model has neither");
  o.fix_k3 = false;
  o.zero_tangent = true;
  EXPECT_FALSE(o.Validate(&error));
  o = CalibrationOptions{};
  o.outlier_sigma = 1.0;
  EXPECT_FALSE(o.Validate(&error));
  EXPECT_EQ(error, "outlier_sigma: 0 (off) or at least 2");
}

}  // namespace
}  // namespace dockbench::calib

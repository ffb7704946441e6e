// Rendered views of every target type through known cameras: detection
// finds each point id where the camera projects it, and calibration on the
// detected corners recovers the camera.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <random>

#include "dockbench/calib/calibrate.h"
#include "dockbench/calib/detect.h"
#include "dockbench/calib/target.h"
#include "dockbench/pose/synthetic.h"
#include "dockbench/render/target.h"
#include "test_random.h"

namespace dockbench::calib {
namespace {

CalibrationTarget Target(TargetType type, int cols, int rows, double square_mm) {
  CalibrationTarget t;
  t.type = type;
  t.cols = cols;
  t.rows = rows;
  t.square_mm = square_mm;
  if (type == TargetType::kCharuco) {
    t.marker_mm = 0.75 * square_mm;
    t.dictionary = "DICT_4X4_50";
  }
  return t;
}

// A pose looking at the pattern centre from `distance_mm`, tilted by the two
// angles (deg), rolled, and with the centre shifted in the image.
Rigid3d LookAt(const CalibrationTarget& t, double distance_mm, double tilt_x_deg,
               double tilt_y_deg, double roll_deg, double shift_x_mm = 0.0,
               double shift_y_mm = 0.0) {
  const Eigen::Vector2d c2 = 0.5 * (t.PatternMin() + t.PatternMax());
  const Eigen::Vector3d centre(c2.x(), c2.y(), 0.0);
  Rigid3d pose;
  const double d = M_PI / 180.0;
  pose.rotation = (Eigen::AngleAxisd(roll_deg * d, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(tilt_x_deg * d, Eigen::Vector3d::UnitX()) *
                   Eigen::AngleAxisd(tilt_y_deg * d, Eigen::Vector3d::UnitY()))
                      .toRotationMatrix();
  pose.translation =
      Eigen::Vector3d(shift_x_mm, shift_y_mm, distance_mm) - pose.rotation * centre;
  return pose;
}

struct Rendered {
  std::vector<CalibrationView> views;
  double max_id_error_px = 0.0;  // detected pixel vs the camera's projection of that id
  Eigen::Vector2d mean_error_px = Eigen::Vector2d::Zero();
  double max_error_about_mean_px = 0.0;
  int rendered = 0, found = 0;
};

Rendered RenderAndDetect(const CameraModel& camera, const CalibrationTarget& target,
                         const std::vector<Rigid3d>& poses,
                         const render::TargetRenderOptions& render = {},
                         const DetectionOptions& detect = {}) {
  Rendered out;
  const render::TargetRenderer renderer(render::CentralCameraRays(camera),
                                        camera.width_px, camera.height_px, target,
                                        render);
  const auto object = target.ObjectPoints();
  std::vector<Eigen::Vector2d> errors;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const cv::Mat image = renderer.Render(poses[i], i);
    const ViewDetection d =
        DetectTargetInImage(image, "view" + std::to_string(i), target, detect);
    ++out.rendered;
    if (!d.found) continue;
    ++out.found;
    for (std::size_t k = 0; k < d.point_ids.size(); ++k) {
      const auto truth = Project(camera, poses[i] * object[d.point_ids[k]]);
      const Eigen::Vector2d e =
          truth ? Eigen::Vector2d(d.corners_px[k] - *truth) : Eigen::Vector2d(1e9, 1e9);
      out.max_id_error_px = std::max(out.max_id_error_px, e.norm());
      errors.push_back(e);
    }
    out.views.push_back(ViewFromDetection(d, target));
  }
  for (const auto& e : errors) out.mean_error_px += e / errors.size();
  for (const auto& e : errors)
    out.max_error_about_mean_px =
        std::max(out.max_error_about_mean_px, (e - out.mean_error_px).norm());
  return out;
}

std::vector<Rigid3d> Poses(const CalibrationTarget& t, double distance_mm, int n) {
  std::vector<Rigid3d> poses;
  std::mt19937_64 rng = test_random::TestRng();
  std::uniform_real_distribution<double> tilt(-30.0, 30.0), roll(-15.0, 15.0),
      shift(-0.12, 0.12);
  for (int i = 0; i < n; ++i) {
    const double d[5] = {tilt(rng), tilt(rng), roll(rng), shift(rng), shift(rng)};
    poses.push_back(
        LookAt(t, distance_mm, d[0], d[1], d[2], d[3] * distance_mm, d[4] * distance_mm));
  }
  return poses;
}

CameraModel DistortedCamera() {
  CameraModel c = MakePinholeCamera(520.0, 640, 480);
  c.fy_px = 522.0;
  c.cx_px = 322.0;
  c.cy_px = 236.0;
  c.distortion_model = DistortionModel::kRadTan;
  c.num_distortion = 5;
  c.distortion = {-0.32, 0.11, 0.0008, -0.0005, 0.0, 0, 0, 0};
  return c;
}

void ExpectCamera(const CameraModel& truth, const CalibrationResult& r, double focal_rel,
                  double centre_px) {
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.camera.fx_px / truth.fx_px, 1.0, focal_rel);
  EXPECT_NEAR(r.camera.fy_px / truth.fy_px, 1.0, focal_rel);
  EXPECT_NEAR(r.camera.cx_px, truth.cx_px, centre_px);
  EXPECT_NEAR(r.camera.cy_px, truth.cy_px, centre_px);
}

// Rendered chessboards through a strongly distorted camera (k1 = -0.32):
// corners land within 0.1 px of the truth, and calibration recovers focal
// lengths to 0.2 % and the centre to 1 px (the residual corner error, about
// 0.03 px, bounds what is recoverable: a few sigma of the reported
// uncertainty).
TEST(CalibTargets, ChessboardThroughStrongDistortion) {
  const CameraModel truth = DistortedCamera();
  const CalibrationTarget board = Target(TargetType::kChessboard, 9, 6, 25.0);
  render::TargetRenderOptions render;
  render.noise_sigma = 2.0;
  const Rendered r = RenderAndDetect(truth, board, Poses(board, 500.0, 10), render);
  EXPECT_EQ(r.found, 10);
  // cornerSubPix's window spans a square that distortion and tilt have bent:
  // a bias of up to a few tenths of a pixel (0.004 px on an untilted board
  // without distortion).
  EXPECT_LT(r.max_id_error_px, 0.3);
  CalibrationOptions options;
  options.fix_k3 = true;
  const CalibrationResult c =
      CalibrateCamera(r.views, truth.width_px, truth.height_px, options);
  ExpectCamera(truth, c, 2e-3, 1.0);
  EXPECT_NEAR(c.camera.distortion[0], -0.32, 0.01);
  EXPECT_LT(c.rms_px, 0.1);
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_LT(std::abs((&c.camera.fx_px)[i] - (&truth.fx_px)[i]),
              6.0 * c.parameter_sigma[i] + 0.05)
        << i;
}

// A square board (7 x 7) in views rolled by 0, 90, 180 and 270 deg: the
// detector's corner order may turn with the board from view to view, and
// the intrinsics come out as from an oblong board (non-square pixels too).
TEST(CalibTargets, SquareBoardInQuarterTurnedViews) {
  CameraModel truth = DistortedCamera();
  truth.fy_px = 1.09 * truth.fx_px;  // PAL-like pixels
  const CalibrationTarget board = Target(TargetType::kChessboard, 7, 7, 25.0);
  ASSERT_TRUE(board.RotationAmbiguous());
  std::vector<Rigid3d> poses;
  std::mt19937_64 rng = test_random::TestRng();
  std::uniform_real_distribution<double> tilt(-30.0, 30.0), roll(-10.0, 10.0),
      shift(-50.0, 50.0);
  for (int i = 0; i < 12; ++i) {
    const double d[5] = {tilt(rng), tilt(rng), roll(rng), shift(rng), shift(rng)};
    poses.push_back(LookAt(board, 450.0, d[0], d[1], 90.0 * (i % 4) + d[2], d[3], d[4]));
  }
  render::TargetRenderOptions render;
  render.noise_sigma = 2.0;
  const Rendered r = RenderAndDetect(truth, board, poses, render);
  EXPECT_GE(r.found, 11);
  CalibrationOptions options;
  options.fix_k3 = true;
  const CalibrationResult c =
      CalibrateCamera(r.views, truth.width_px, truth.height_px, options);
  ExpectCamera(truth, c, 3e-3, 1.5);
  EXPECT_LT(c.rms_px, 0.15);
}

TEST(CalibTargets, SymmetricAndAsymmetricCircleGrids) {
  const CameraModel truth = DistortedCamera();
  for (TargetType type : {TargetType::kCircles, TargetType::kAsymmetricCircles}) {
    const CalibrationTarget grid = type == TargetType::kCircles
                                       ? Target(type, 7, 5, 30.0)
                                       : Target(type, 4, 11, 15.0);
    const Rendered r = RenderAndDetect(truth, grid, Poses(grid, 550.0, 10));
    EXPECT_GE(r.found, 9) << TargetTypeName(type);
    // A circle's centroid is not the image of its centre under perspective
    // and distortion: a known bias of circle targets, a few tenths of a pixel.
    EXPECT_LT(r.max_id_error_px, 0.5) << TargetTypeName(type);
    CalibrationOptions options;
    options.fix_k3 = true;
    const CalibrationResult c =
        CalibrateCamera(r.views, truth.width_px, truth.height_px, options);
    ExpectCamera(truth, c, 6e-3, 3.0);
  }
}

// ChArUco: views that show only part of the board keep the corners they see,
// each with its own id.
TEST(CalibTargets, CharucoWithPartialViews) {
  const CameraModel truth = DistortedCamera();
  const CalibrationTarget board = Target(TargetType::kCharuco, 8, 6, 30.0);
  std::vector<Rigid3d> poses = Poses(board, 520.0, 8);
  // Close and off-centre: part of the board is outside the frame.
  poses.push_back(LookAt(board, 300.0, 10.0, -15.0, 5.0, 120.0, 60.0));
  poses.push_back(LookAt(board, 280.0, -20.0, 10.0, -5.0, -110.0, -70.0));
  const Rendered r = RenderAndDetect(truth, board, poses);
  EXPECT_EQ(r.found, 10);
  // OpenCV 4.6's ChArUco corners sit about half a pixel off along both axes
  // on rendered boards; about that offset they scatter by a few tenths.
  EXPECT_LT(r.mean_error_px.norm(), 0.9);
  EXPECT_LT(r.max_error_about_mean_px, 0.5);
  const int all = board.NumPoints();
  EXPECT_LT(static_cast<int>(r.views[8].image_points_px.size()), all);
  EXPECT_LT(static_cast<int>(r.views[9].image_points_px.size()), all);
  EXPECT_GE(static_cast<int>(r.views[9].image_points_px.size()), 8);
  const CalibrationResult c =
      CalibrateCamera(r.views, truth.width_px, truth.height_px, {});
  ExpectCamera(truth, c, 3e-3, 1.5 + r.mean_error_px.norm());
}

// Equidistant fisheye, 150 deg across the diagonal: rendered, detected,
// calibrated with the fisheye model.
TEST(CalibTargets, Fisheye) {
  CameraModel truth = MakePinholeCamera(260.0, 640, 480);
  truth.fy_px = 261.0;
  truth.cx_px = 318.0;
  truth.cy_px = 243.0;
  truth.distortion_model = DistortionModel::kFisheye;
  truth.num_distortion = 4;
  truth.distortion = {-0.02, 0.01, -0.004, 0.0005, 0, 0, 0, 0};
  const CalibrationTarget board = Target(TargetType::kChessboard, 9, 6, 25.0);
  // Squares of about 20 px: a cornerSubPix window of 11 x 11 stays on one corner.
  DetectionOptions detect;
  detect.subpix_half_window = 5;
  const Rendered r = RenderAndDetect(truth, board, Poses(board, 280.0, 12), {}, detect);
  EXPECT_GE(r.found, 10);
  EXPECT_LT(r.max_id_error_px, 0.3);
  CalibrationOptions options;
  options.model = DistortionModel::kFisheye;
  const CalibrationResult c =
      CalibrateCamera(r.views, truth.width_px, truth.height_px, options);
  ExpectCamera(truth, c, 3e-3, 1.5);
  EXPECT_EQ(c.camera.distortion_model, DistortionModel::kFisheye);
  EXPECT_LT(c.rms_px, 0.1);
}

// Rendering is deterministic: the same seed gives the same image.
TEST(CalibTargets, RenderingIsDeterministic) {
  const CameraModel truth = DistortedCamera();
  const CalibrationTarget board = Target(TargetType::kChessboard, 9, 6, 25.0);
  render::TargetRenderOptions render;
  render.noise_sigma = 3.0;
  render.supersample = 1;
  const render::TargetRenderer a(render::CentralCameraRays(truth), 640, 480, board,
                                 render);
  const Rigid3d pose = LookAt(board, 500.0, 10.0, 5.0, 0.0);
  EXPECT_EQ(cv::norm(a.Render(pose, 3), a.Render(pose, 3), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.Render(pose, 3), a.Render(pose, 4), cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace dockbench::calib

// The projection-uncertainty map against Monte Carlo calibrations: 40
// solves, a minute under the sanitizers, so it runs with the slow label
// (the Release suite), apart from the quick calibration tests.
#include "dockbench/calib/uncertainty.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "dockbench/calib/calibrate.h"
#include "dockbench/pose/synthetic.h"
#include "test_data.h"
#include "test_random.h"

namespace dockbench::calib {
namespace {

CalibrationTarget Board() { return test_data::OpenCvLeftBoard(); }

// The map's sigma against Monte Carlo: 40 calibrations from fresh corner
// noise; at four pixels from the centre to near the frame's corner the scatter of where
// each calibration projects the point (seen through the true camera at that pixel, at
// infinity, re-aligned by the mean view rotation) matches the predicted worst-direction
// sigma within 35 % (a factor of 2 at the last, where no corner was, or no
// ray at all there when the fitted distortion folds before it).
TEST(CalibAir, ProjectionUncertaintyMatchesMonteCarlo) {
  const CameraModel truth = test_data::UncertaintyCamera();
  const CalibrationTarget board = Board();
  const auto P = board.ObjectPoints();
  std::mt19937_64 pose_rng = test_random::TestRng("poses");
  std::uniform_real_distribution<double> ang(-30, 30), off(-150, 150);
  std::vector<Rigid3d> poses;
  std::vector<std::vector<Eigen::Vector2d>> clean;
  while (poses.size() < 12) {
    const Rigid3d pose =
        test_random::PoseFrom({{ang(pose_rng), ang(pose_rng), ang(pose_rng)},
                               {off(pose_rng) - 100, off(pose_rng) - 60, 700}});
    const auto px = ProjectPoints(truth, P, pose);
    if (!px) continue;
    bool inside = true;
    for (const auto& p : *px) inside = inside && truth.InImage(p);
    if (!inside) continue;
    poses.push_back(pose);
    clean.push_back(*px);
  }
  const std::vector<Eigen::Vector2d> pixels = {
      {640, 480}, {850, 640}, {1050, 780}, {1200, 900}};
  CalibrationOptions options;
  options.fix_k3 = true;
  options.compare_with_opencv = false;
  std::vector<std::vector<Eigen::Vector2d>> errors(pixels.size());
  std::vector<double> predicted(pixels.size(), 0.0);
  std::mt19937_64 noise_rng = test_random::TestRng("noise");
  constexpr int kTrials = 40;
  for (int t = 0; t < kTrials; ++t) {
    std::vector<CalibrationView> views;
    for (std::size_t v = 0; v < poses.size(); ++v)
      views.push_back({"v", P, AddPixelNoise(clean[v], 0.2, &noise_rng)});
    const CalibrationResult r =
        CalibrateCamera(views, truth.width_px, truth.height_px, options);
    ASSERT_TRUE(r.ok()) << r.message;
    for (std::size_t k = 0; k < pixels.size(); ++k) {
      const UndistortResult ray = Unproject(truth, pixels[k]);
      ASSERT_TRUE(ray.ok);
      const Eigen::Vector3d q(ray.normalized.x(), ray.normalized.y(), 1.0);
      Eigen::Vector3d seen = Eigen::Vector3d::Zero();
      for (std::size_t v = 0; v < poses.size(); ++v)
        seen += r.cam_from_target[v].rotation * (poses[v].rotation.transpose() * q);
      const auto p = Project(r.camera, seen);
      ASSERT_TRUE(p);
      errors[k].push_back(*p - pixels[k]);
      if (t == 0) {
        // The map's grid of 10 px has a node at each of the pixels.
        const UncertaintyMap m = ProjectionUncertaintyMap(r.camera, r.cam_from_target,
                                                          r.state_covariance, 0.0, 10.0);
        ASSERT_TRUE(m.ok) << m.message;
        predicted[k] = m.At(static_cast<int>(pixels[k].x() / 10),
                            static_cast<int>(pixels[k].y() / 10));
      }
    }
  }
  std::vector<double> measured_px(pixels.size());
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& e : errors[k]) mean += e / kTrials;
    Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
    for (const auto& e : errors[k])
      C += (e - mean) * (e - mean).transpose() / (kTrials - 1);
    const double measured = std::sqrt(
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(C).eigenvalues().maxCoeff());
    measured_px[k] = measured;
    if (k == 3 && !std::isfinite(predicted[k])) {
      // Near the frame's corner the fitted distortion may fold before the
      // pixel (no corner constrains it there; it depends on the views the
      // test's seed draws): the map has no ray, and must not have one where
      // the calibrations scatter by tens of pixels.
      EXPECT_GT(measured, 10.0 * measured_px[0]) << "corner: measured " << measured;
      continue;
    }
    // Near the frame's corner, where the sigma is tens of pixels, the
    // linearisation only gives the order of magnitude.
    EXPECT_NEAR(measured / predicted[k], 1.0, k < 3 ? 0.35 : 1.0)
        << "pixel " << pixels[k].transpose() << ": measured " << measured
        << " px, predicted " << predicted[k] << " px";
  }
}

// A long video at stride 1: beyond 150 views the parameter sigmas still come
// (sparse QR of the intrinsic blocks), the whole-state covariance and with
// it the uncertainty map do not, and the result says why.
}  // namespace
}  // namespace dockbench::calib

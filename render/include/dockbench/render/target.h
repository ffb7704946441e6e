// Synthetic images of a calibration target, ray-traced per pixel so that
// any central or non-central camera (a distorted pinhole, a fisheye, a
// camera behind a flat port) renders exactly: each pixel sample's ray meets
// the target plane, and the printed pattern is read there. Deterministic:
// the same inputs and seed give the same image. Used by the tests to check
// detection and calibration against known ground truth.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <opencv2/core/mat.hpp>

#include "dockbench/calib/target.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/rigid3.h"

namespace dockbench::render {

// The ray of a pixel in the camera frame: origin (mm) and direction; false
// when the pixel has no ray (outside the model's valid region).
using PixelRayFunction =
    std::function<bool(const Eigen::Vector2d& pixel, Eigen::Vector3d* origin_mm,
                       Eigen::Vector3d* direction)>;

// Rays of a central camera model through its projection centre.
PixelRayFunction CentralCameraRays(const CameraModel& camera);

struct TargetRenderOptions {
  int supersample = 3;         // samples per pixel along each axis
  double blur_sigma_px = 0.0;  // Gaussian optical blur after sampling
  double noise_sigma = 0.0;    // Gaussian noise, gray levels of 255
  std::uint64_t seed = 1;
  double paper_margin_squares = 1.0;  // white paper around the pattern
  int background = 90;                // gray level where no paper is seen
};

// Renders views of one target through one camera; the rays are traced once.
class TargetRenderer {
 public:
  TargetRenderer(const PixelRayFunction& rays, int width_px, int height_px,
                 const calib::CalibrationTarget& target,
                 const TargetRenderOptions& options = {});
  ~TargetRenderer();
  // 8-bit gray image of the target seen with pose cam_from_target (mm).
  cv::Mat Render(const Rigid3d& cam_from_target, std::uint64_t view_seed = 0) const;

  struct Impl;  // defined in the source only

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace dockbench::render

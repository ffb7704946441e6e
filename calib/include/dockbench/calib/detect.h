// Target detection in images with OpenCV: findChessboardCorners (classic,
// refined by cornerSubPix) or findChessboardCornersSB. The cornerSubPix
// window and termination are options because reference results depend on
// them (the published left_intrinsics.yml needs eps = 0.1).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dockbench/calib/target.h"

namespace dockbench {

struct DetectionOptions {
  bool use_sector_based = false;  // findChessboardCornersSB instead of the classic detector
  int subpix_half_window = 11;    // cv::Size(11, 11): a 23 x 23 search window
  int subpix_max_iterations = 30;
  double subpix_epsilon = 1e-4;
};

struct ViewDetection {
  std::string image_path;
  bool readable = false;
  bool found = false;
  int width_px = 0, height_px = 0;
  std::vector<Eigen::Vector2d> corners_px;  // target order (ObjectPoints)
  std::string message;                      // why not found / not readable
};

ViewDetection DetectTarget(const std::string& image_path, const CalibrationTarget& target,
                           const DetectionOptions& options = {});

// Image files of a folder (sorted by name) or of a glob pattern.
std::vector<std::string> ListImages(const std::string& folder_or_glob);

}  // namespace dockbench

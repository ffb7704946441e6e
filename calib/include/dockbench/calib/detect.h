// Target detection in images with OpenCV:
// - chessboard: findChessboardCorners (classic, refined by cornerSubPix) or
//   findChessboardCornersSB. The cornerSubPix window and termination are
//   options because reference results depend on them (the published
//   left_intrinsics.yml needs eps = 0.1);
// - circle grids: findCirclesGrid with a blob detector sized to the image;
// - ChArUco: aruco::detectMarkers, then interpolateCornersCharuco; a view
//   that shows only part of the board is kept when it has enough corners
//   spread over more than one row and column of the board.
#pragma once

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "dockbench/calib/target.h"
#include "dockbench/calib/view.h"

namespace dockbench::calib {

struct DetectionOptions {
  bool use_sector_based =
      false;                    // findChessboardCornersSB instead of the classic detector
  int subpix_half_window = 11;  // cv::Size(11, 11): a 23 x 23 search window
  int subpix_max_iterations = 30;
  double subpix_epsilon = 1e-4;
  int charuco_min_corners = 8;  // fewer ChArUco corners: the view is not used
  bool Validate(std::string* error) const;
};

struct ViewDetection {
  std::string image_path;  // or "video.mp4#frame 120"
  bool readable = false;
  bool found = false;
  int width_px = 0, height_px = 0;
  std::vector<int> point_ids;  // indices into CalibrationTarget::ObjectPoints()
  std::vector<Eigen::Vector2d> corners_px;  // pixel of each point id
  std::string message;                      // why not found / not readable
};

ViewDetection DetectTarget(const std::string& image_path, const CalibrationTarget& target,
                           const DetectionOptions& options = {});
// The same on an image in memory (8-bit gray or BGR); `name` labels it.
ViewDetection DetectTargetInImage(const cv::Mat& image, const std::string& name,
                                  const CalibrationTarget& target,
                                  const DetectionOptions& options = {});

// The view of a detection: the object points of its point ids.
CalibrationView ViewFromDetection(const ViewDetection& detection,
                                  const CalibrationTarget& target);

}  // namespace dockbench::calib

#include "dockbench/calib/detect.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>  // IMREAD_* only: decoding is the codecs plugin's
#include <opencv2/imgproc.hpp>
#include <set>

#include "dockbench/io/image_io.h"

namespace dockbench::calib {
namespace {

bool DetectChessboard(const cv::Mat& gray, const CalibrationTarget& target,
                      const DetectionOptions& options,
                      std::vector<cv::Point2f>* corners) {
  const cv::Size pattern(target.cols, target.rows);
  if (options.use_sector_based)
    return cv::findChessboardCornersSB(gray, pattern, *corners,
                                       cv::CALIB_CB_NORMALIZE_IMAGE);
  // The fast check first (it rejects images without a board at once), then
  // the full search where it said no: on the interlaced, strongly distorted
  // underwater views of donn-pool the fast check rejects 8 of the 14 views
  // the full search finds (docs/calibration.md).
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  if (!cv::findChessboardCorners(gray, pattern, *corners,
                                 flags | cv::CALIB_CB_FAST_CHECK) &&
      !cv::findChessboardCorners(gray, pattern, *corners, flags))
    return false;
  cv::cornerSubPix(
      gray, *corners, cv::Size(options.subpix_half_window, options.subpix_half_window),
      cv::Size(-1, -1),
      cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT,
                       options.subpix_max_iterations, options.subpix_epsilon));
  return true;
}

bool DetectCircles(const cv::Mat& gray, const CalibrationTarget& target,
                   std::vector<cv::Point2f>* centres) {
  // OpenCV's default blob detector stops at 5000 px^2, which a close circle
  // on a megapixel frame exceeds.
  cv::SimpleBlobDetector::Params params;
  params.minArea = 9;
  params.maxArea = static_cast<float>(gray.total()) / 16.0f;
  const auto blobs = cv::SimpleBlobDetector::create(params);
  const int flags = target.type == TargetType::kCircles
                        ? cv::CALIB_CB_SYMMETRIC_GRID
                        : cv::CALIB_CB_ASYMMETRIC_GRID | cv::CALIB_CB_CLUSTERING;
  return cv::findCirclesGrid(gray, cv::Size(target.cols, target.rows), *centres, flags,
                             blobs);
}

// ChArUco corners of a (possibly partial) view; ids are OpenCV's corner ids,
// which are our point ids.
std::string DetectCharuco(const cv::Mat& gray, const CalibrationTarget& target,
                          const DetectionOptions& options,
                          std::vector<cv::Point2f>* corners, std::vector<int>* ids) {
  const auto dictionary =
      cv::aruco::getPredefinedDictionary(ArucoDictionaryId(target.dictionary));
  // OpenCV's board is in the units of its square; mm keeps ours.
  const auto board = cv::aruco::CharucoBoard::create(
      target.cols, target.rows, static_cast<float>(target.square_mm),
      static_cast<float>(target.marker_mm), dictionary);
  std::vector<std::vector<cv::Point2f>> marker_corners, rejected;
  std::vector<int> marker_ids;
  cv::aruco::detectMarkers(gray, dictionary, marker_corners, marker_ids,
                           cv::aruco::DetectorParameters::create(), rejected);
  if (marker_ids.empty()) return "no ArUco marker of " + target.dictionary + " found";
  cv::aruco::interpolateCornersCharuco(marker_corners, marker_ids, gray, board, *corners,
                                       *ids);
  // No second cornerSubPix here: on rendered boards OpenCV 4.6's corners sit
  // about half a pixel off along both axes (cx and cy absorb it), and a
  // re-refinement that removes that offset there raised the RMS on the real
  // charuco-cam sets from 1.31 / 0.79 to 2.0 / 1.3 px (docs/calibration.md).
  if (static_cast<int>(ids->size()) < options.charuco_min_corners)
    return std::to_string(marker_ids.size()) + " markers but only " +
           std::to_string(ids->size()) + " ChArUco corners (need " +
           std::to_string(options.charuco_min_corners) + ")";
  // Corners on one board row or column fix no homography.
  std::set<int> board_rows, board_cols;
  for (int id : *ids) {
    board_rows.insert(id / (target.cols - 1));
    board_cols.insert(id % (target.cols - 1));
  }
  if (board_rows.size() < 2 || board_cols.size() < 2)
    return "the ChArUco corners found lie on one line of the board";
  return "";
}

// Why a chessboard or circle grid was not found: what was tried, and what
// else there is to try (OpenCV's detectors say only yes or no).
std::string NotFound(const CalibrationTarget& target, const DetectionOptions& options) {
  const std::string size =
      std::to_string(target.cols) + " x " + std::to_string(target.rows);
  if (target.type == TargetType::kChessboard)
    return options.use_sector_based
               ? "no " + size +
                     " inner-corner chessboard found by findChessboardCornersSB "
                     "(normalised image); without --sb the classic detector is tried"
               : "no " + size +
                     " inner-corner chessboard found by findChessboardCorners (fast "
                     "check, then the full search, adaptive threshold, normalised "
                     "image); --sb tries findChessboardCornersSB";
  return "no " + size +
         " grid of circles found by findCirclesGrid (blobs of 9 px^2 up to " +
         "a sixteenth of the image)";
}

}  // namespace

bool DetectionOptions::Validate(std::string* error) const {
  std::string why;
  if (subpix_half_window < 1 || subpix_half_window > 100)
    why = "subpix_half_window: must be in [1, 100]";
  else if (subpix_max_iterations < 1)
    why = "subpix_max_iterations: must be at least 1";
  else if (!(subpix_epsilon > 0.0))
    why = "subpix_epsilon: must be positive";
  else if (charuco_min_corners < 4)
    why = "charuco_min_corners: must be at least 4";
  if (!why.empty() && error) *error = why;
  return why.empty();
}

ViewDetection DetectTargetInImage(const cv::Mat& image, const std::string& name,
                                  const CalibrationTarget& target,
                                  const DetectionOptions& options) {
  ViewDetection v;
  v.image_path = name;
  if (image.empty() || image.depth() != CV_8U ||
      (image.channels() != 1 && image.channels() != 3)) {
    v.message = "not an 8-bit gray or colour image";
    return v;
  }
  v.readable = true;
  v.width_px = image.cols;
  v.height_px = image.rows;
  cv::Mat gray = image;
  if (image.channels() == 3) cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  std::string why;
  if (!options.Validate(&why)) {
    v.message = why;
    return v;
  }
  std::vector<cv::Point2f> corners;
  try {
    switch (target.type) {
      case TargetType::kChessboard:
        v.found = DetectChessboard(gray, target, options, &corners);
        break;
      case TargetType::kCircles:
      case TargetType::kAsymmetricCircles:
        v.found = DetectCircles(gray, target, &corners);
        break;
      case TargetType::kCharuco:
        why = DetectCharuco(gray, target, options, &corners, &v.point_ids);
        v.found = why.empty();
        break;
    }
  } catch (const cv::Exception& e) {
    v.found = false;
    v.message = std::string("detection failed: ") + e.what();
    return v;
  }
  if (!v.found) {
    v.point_ids.clear();
    v.message = why.empty() ? NotFound(target, options) : why;
    return v;
  }
  if (target.type != TargetType::kCharuco)
    for (int i = 0; i < static_cast<int>(corners.size()); ++i) v.point_ids.push_back(i);
  for (const auto& c : corners) v.corners_px.emplace_back(c.x, c.y);
  return v;
}

ViewDetection DetectTarget(const std::string& image_path, const CalibrationTarget& target,
                           const DetectionOptions& options) {
  std::string error;
  const cv::Mat image = io::ReadImageFile(image_path, cv::IMREAD_GRAYSCALE, &error);
  if (image.empty()) {
    ViewDetection v;
    v.image_path = image_path;
    v.message = error.substr(std::min(
        error.size(), image_path.size() + 2));  // the reason; the caller names the file
    return v;
  }
  return DetectTargetInImage(image, image_path, target, options);
}

CalibrationView ViewFromDetection(const ViewDetection& detection,
                                  const CalibrationTarget& target) {
  CalibrationView view;
  view.name = detection.image_path;
  const std::vector<Eigen::Vector3d> object = target.ObjectPoints();
  for (std::size_t i = 0; i < detection.point_ids.size(); ++i) {
    view.object_points_mm.push_back(object[detection.point_ids[i]]);
    view.image_points_px.push_back(detection.corners_px[i]);
  }
  return view;
}

}  // namespace dockbench::calib

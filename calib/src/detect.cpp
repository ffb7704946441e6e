#include "dockbench/calib/detect.h"

#include <algorithm>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace dockbench {

ViewDetection DetectTarget(const std::string& image_path, const CalibrationTarget& target,
                           const DetectionOptions& options) {
  ViewDetection v;
  v.image_path = image_path;
  cv::Mat gray;
  try {
    gray = cv::imread(image_path, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    v.message = std::string("cannot read image: ") + e.what();
    return v;
  }
  if (gray.empty()) {
    v.message = "cannot read image (missing, unreadable or not an image)";
    return v;
  }
  v.readable = true;
  v.width_px = gray.cols;
  v.height_px = gray.rows;
  const cv::Size pattern(target.cols, target.rows);
  std::vector<cv::Point2f> corners;
  try {
    if (options.use_sector_based) {
      v.found = cv::findChessboardCornersSB(gray, pattern, corners, cv::CALIB_CB_NORMALIZE_IMAGE);
    } else {
      v.found = cv::findChessboardCorners(
          gray, pattern, corners,
          cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK);
      if (v.found)
        cv::cornerSubPix(gray, corners, cv::Size(options.subpix_half_window, options.subpix_half_window),
                         cv::Size(-1, -1),
                         cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT,
                                          options.subpix_max_iterations, options.subpix_epsilon));
    }
  } catch (const cv::Exception& e) {
    v.found = false;
    v.message = std::string("detection failed: ") + e.what();
    return v;
  }
  if (!v.found) {
    v.message = "target not found";
    return v;
  }
  for (const auto& c : corners) v.corners_px.emplace_back(c.x, c.y);
  return v;
}

std::vector<std::string> ListImages(const std::string& folder_or_glob) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  std::error_code ec;
  if (fs::is_directory(folder_or_glob, ec)) {
    for (const auto& e : fs::directory_iterator(folder_or_glob, ec)) {
      if (!e.is_regular_file()) continue;
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
      if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" ||
          ext == ".tiff" || ext == ".pgm" || ext == ".ppm")
        out.push_back(e.path().string());
    }
  } else {
    std::vector<cv::String> found;
    try {
      cv::glob(folder_or_glob, found, false);
    } catch (const cv::Exception&) {
      found.clear();  // a pattern in a missing folder matches nothing
    }
    for (const auto& f : found) out.push_back(f);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace dockbench

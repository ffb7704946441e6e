// Real calibration images for the calib tests: ../shared/data through
// DOCKBENCH_SHARED_DATA (scripts/test.sh sets it when the folder exists;
// tests skip without it), and the views of a folder that show the target.
#pragma once

#include <cstdlib>
#include <string>
#include <vector>

#include "dockbench/calib/detect.h"
#include "dockbench/io/image_io.h"
#include "dockbench/pose/camera.h"

namespace dockbench::calib::test_data {

// The board of OpenCV's left01..14 samples: 9 x 6 inner corners, 25 mm.
inline CalibrationTarget OpenCvLeftBoard() {
  CalibrationTarget t;
  t.cols = 9;
  t.rows = 6;
  t.square_mm = 25.0;
  return t;
}

// The camera of the projection-uncertainty tests: 1280 x 960, f 800 px,
// k1 -0.2, k2 0.05.
inline CameraModel UncertaintyCamera() {
  CameraModel truth = MakePinholeCamera(800.0, 1280, 960);
  truth.distortion_model = DistortionModel::kRadTan;
  truth.num_distortion = 5;
  truth.distortion = {-0.2, 0.05, 0.0, 0.0, 0.0, 0, 0, 0};
  return truth;
}

// The folder of a set, or "" when it is not there.
inline std::string SharedData(const char* set) {
  const char* root = std::getenv("DOCKBENCH_SHARED_DATA");
  if (!root || !*root) return "";
  const std::string path = std::string(root) + "/" + set;
  return io::ListImages(path).empty() ? "" : path;
}

// The views of the images of `dir` in which the target is found.
inline std::vector<CalibrationView> ViewsWithTarget(const std::string& dir,
                                                    const CalibrationTarget& target) {
  std::vector<CalibrationView> views;
  for (const auto& path : io::ListImages(dir)) {
    const ViewDetection d = DetectTarget(path, target);
    if (d.found) views.push_back(ViewFromDetection(d, target));
  }
  return views;
}

}  // namespace dockbench::calib::test_data

// One image of the target: the object points seen and their pixels.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace dockbench::calib {

struct CalibrationView {
  std::string name;
  std::vector<Eigen::Vector3d> object_points_mm;  // target frame, z = 0
  std::vector<Eigen::Vector2d> image_points_px;
};

}  // namespace dockbench::calib

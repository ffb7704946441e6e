// Calibration targets (YAML):
//   type: chessboard
//   inner_corners: [9, 6]     # columns, rows of inner corners
//   square_mm: 25
// Object points lie in the target plane z = 0, row-major from the first
// detected corner, in mm.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace dockbench {

enum class TargetType { kChessboard };

struct CalibrationTarget {
  TargetType type = TargetType::kChessboard;
  int cols = 0, rows = 0;  // inner corners
  double square_mm = 0.0;

  int NumPoints() const { return cols * rows; }
  std::vector<Eigen::Vector3d> ObjectPoints() const;
};

std::optional<CalibrationTarget> ReadTargetFile(const std::string& path, std::string* error);
std::optional<CalibrationTarget> ParseTargetYaml(const std::string& text, const std::string& source,
                                                 std::string* error);

}  // namespace dockbench

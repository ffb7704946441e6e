// Calibration targets (YAML). Four kinds, as OpenCV detects them:
//   type: chessboard            inner_corners: [9, 6]   square_mm: 25
//   type: circles               circles: [4, 11]        spacing_mm: 20
//   type: asymmetric_circles    circles: [4, 11]        spacing_mm: 20
//   type: charuco               squares: [20, 20]       square_mm: 4
//                               marker_mm: 3.2          dictionary: DICT_4X4_1000
// Object points lie in the target plane z = 0, in mm, x along a row, y down
// the rows, and are indexed by a point id: row-major for the grids (OpenCV's
// order), the chessboard-corner id for ChArUco (OpenCV's, board origin at the
// outer corner of the first square). A ChArUco view may show any subset of
// the corners (a partial view); the grids must be seen whole.
// Asymmetric circle grids follow OpenCV's convention: circle (row i, column j)
// lies at ((2 j + i % 2) s, i s) with s = spacing_mm.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace dockbench::calib {

enum class TargetType { kChessboard, kCircles, kAsymmetricCircles, kCharuco };

// "chessboard", "circles", "asymmetric_circles", "charuco".
const char* TargetTypeName(TargetType type);

struct CalibrationTarget {
  TargetType type = TargetType::kChessboard;
  // Chessboard: inner corners; circle grids: circles per row and rows;
  // ChArUco: squares along x and y.
  int cols = 0, rows = 0;
  double square_mm = 0.0;  // chessboard and ChArUco square side; circle-grid spacing
  double marker_mm = 0.0;  // ChArUco marker side
  std::string
      dictionary;  // ChArUco: an OpenCV predefined dictionary name, e.g. DICT_4X4_1000

  bool PartialViews() const { return type == TargetType::kCharuco; }
  // A square grid of corners or circles: turned by 90 deg it reads the same,
  // so the views' poses hold only up to that turn (intrinsics are unaffected).
  bool RotationAmbiguous() const {
    return cols == rows &&
           (type == TargetType::kChessboard || type == TargetType::kCircles);
  }
  // Number of point ids: all corners or circle centres.
  int NumPoints() const;
  // Object point of every id, in id order.
  std::vector<Eigen::Vector3d> ObjectPoints() const;
  // Extent of the printed pattern in the target frame (mm), for rendering
  // and coverage: [min_x, min_y] .. [max_x, max_y] of the paper.
  Eigen::Vector2d PatternMin() const;
  Eigen::Vector2d PatternMax() const;
};

// OpenCV's predefined ArUco dictionary id of a name, or -1.
int ArucoDictionaryId(const std::string& name);

std::optional<CalibrationTarget> ReadTargetFile(const std::string& path,
                                                std::string* error);
std::optional<CalibrationTarget> ParseTargetYaml(const std::string& text,
                                                 const std::string& source,
                                                 std::string* error);

}  // namespace dockbench::calib

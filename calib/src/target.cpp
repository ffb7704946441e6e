#include "dockbench/calib/target.h"

#include <opencv2/aruco/dictionary.hpp>

#include "dockbench/io/file_util.h"
#include "dockbench/io/yaml_fields.h"

namespace dockbench::calib {
namespace {

struct DictionaryName {
  const char* name;
  int id;
};
#define DOCKBENCH_DICT(n) \
  { #n, cv::aruco::n }
const DictionaryName kDictionaries[] = {
    DOCKBENCH_DICT(DICT_4X4_50),         DOCKBENCH_DICT(DICT_4X4_100),
    DOCKBENCH_DICT(DICT_4X4_250),        DOCKBENCH_DICT(DICT_4X4_1000),
    DOCKBENCH_DICT(DICT_5X5_50),         DOCKBENCH_DICT(DICT_5X5_100),
    DOCKBENCH_DICT(DICT_5X5_250),        DOCKBENCH_DICT(DICT_5X5_1000),
    DOCKBENCH_DICT(DICT_6X6_50),         DOCKBENCH_DICT(DICT_6X6_100),
    DOCKBENCH_DICT(DICT_6X6_250),        DOCKBENCH_DICT(DICT_6X6_1000),
    DOCKBENCH_DICT(DICT_7X7_50),         DOCKBENCH_DICT(DICT_7X7_100),
    DOCKBENCH_DICT(DICT_7X7_250),        DOCKBENCH_DICT(DICT_7X7_1000),
    DOCKBENCH_DICT(DICT_ARUCO_ORIGINAL),
};
#undef DOCKBENCH_DICT

// Number of markers a dictionary holds.
int DictionarySize(int id) {
  return cv::aruco::getPredefinedDictionary(id)->bytesList.rows;
}

}  // namespace

const char* TargetTypeName(TargetType type) {
  switch (type) {
    case TargetType::kChessboard:
      return "chessboard";
    case TargetType::kCircles:
      return "circles";
    case TargetType::kAsymmetricCircles:
      return "asymmetric_circles";
    case TargetType::kCharuco:
      return "charuco";
  }
  return "?";
}

int ArucoDictionaryId(const std::string& name) {
  for (const auto& d : kDictionaries)
    if (name == d.name) return d.id;
  return -1;
}

int CalibrationTarget::NumPoints() const {
  return type == TargetType::kCharuco ? (cols - 1) * (rows - 1) : cols * rows;
}

std::vector<Eigen::Vector3d> CalibrationTarget::ObjectPoints() const {
  std::vector<Eigen::Vector3d> out;
  switch (type) {
    case TargetType::kChessboard:
    case TargetType::kCircles:
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c)
          out.emplace_back(c * square_mm, r * square_mm, 0.0);
      break;
    case TargetType::kAsymmetricCircles:
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c)
          out.emplace_back((2 * c + r % 2) * square_mm, r * square_mm, 0.0);
      break;
    case TargetType::kCharuco:
      // OpenCV 4.6 CharucoBoard: corner (x, y) of the inner grid at
      // ((x + 1) s, (y + 1) s), id y (squaresX - 1) + x.
      for (int r = 0; r < rows - 1; ++r)
        for (int c = 0; c < cols - 1; ++c)
          out.emplace_back((c + 1) * square_mm, (r + 1) * square_mm, 0.0);
      break;
  }
  return out;
}

Eigen::Vector2d CalibrationTarget::PatternMin() const {
  switch (type) {
    case TargetType::kChessboard:
      return Eigen::Vector2d(-square_mm, -square_mm);
    case TargetType::kCircles:
    case TargetType::kAsymmetricCircles:
      return Eigen::Vector2d(-square_mm, -square_mm);
    case TargetType::kCharuco:
      return Eigen::Vector2d(0.0, 0.0);
  }
  return Eigen::Vector2d::Zero();
}

Eigen::Vector2d CalibrationTarget::PatternMax() const {
  switch (type) {
    case TargetType::kChessboard:
      return Eigen::Vector2d(cols * square_mm, rows * square_mm);
    case TargetType::kCircles:
      return Eigen::Vector2d(cols * square_mm, rows * square_mm);
    case TargetType::kAsymmetricCircles:
      return Eigen::Vector2d(2 * cols * square_mm, rows * square_mm);
    case TargetType::kCharuco:
      return Eigen::Vector2d(cols * square_mm, rows * square_mm);
  }
  return Eigen::Vector2d::Zero();
}

std::optional<CalibrationTarget> ParseTargetYaml(const std::string& text,
                                                 const std::string& source,
                                                 std::string* error) {
  using io::yaml_util::FieldError;
  return io::yaml_util::ParseReporting(source, error, [&]() {
    const YAML::Node root = io::yaml_util::LoadYaml(text);
    if (!root.IsMap()) throw FieldError{"(root)", "expected a mapping"};
    CalibrationTarget t;
    const std::string type =
        io::yaml_util::AsString(io::yaml_util::Required(root, "type", ""), "type");
    std::string count_field, size_field;
    if (type == "chessboard") {
      t.type = TargetType::kChessboard;
      count_field = "inner_corners";
      size_field = "square_mm";
    } else if (type == "circles" || type == "asymmetric_circles") {
      t.type = type == "circles" ? TargetType::kCircles : TargetType::kAsymmetricCircles;
      count_field = "circles";
      size_field = "spacing_mm";
    } else if (type == "charuco") {
      t.type = TargetType::kCharuco;
      count_field = "squares";
      size_field = "square_mm";
    } else {
      throw FieldError{
          "type", "unknown target type '" + type +
                      "' (supported: chessboard, circles, asymmetric_circles, charuco)"};
    }
    if (t.type == TargetType::kCharuco)
      io::yaml_util::RejectUnknownKeys(
          root, {"type", "squares", "square_mm", "marker_mm", "dictionary"}, "");
    else
      io::yaml_util::RejectUnknownKeys(
          root, {"type", count_field.c_str(), size_field.c_str()}, "");
    const YAML::Node counts = io::yaml_util::Required(root, count_field, "");
    if (!counts.IsSequence() || counts.size() != 2)
      throw FieldError{count_field, t.type == TargetType::kCharuco
                                        ? "expected [squares along x, along y]"
                                        : "expected [columns, rows]"};
    t.cols = io::yaml_util::AsInt(counts[0], count_field + "[0]");
    t.rows = io::yaml_util::AsInt(counts[1], count_field + "[1]");
    const int min_count = t.type == TargetType::kCharuco ? 3 : 2;
    if (t.cols < min_count || t.rows < min_count || t.cols > 200 || t.rows > 200)
      throw FieldError{count_field,
                       "each count must be in [" + std::to_string(min_count) + ", 200]"};
    // A square grid of corners or circles reads the same turned by 90 deg:
    // the detector's corner order may differ by a quarter turn between
    // views. Each view's order is consistent within the view, which is all
    // intrinsics need (Bouguet's toolbox and OpenCV accept such boards); the
    // views' poses are then defined only up to the board's symmetry, and the
    // report says so (CalibrationTarget::RotationAmbiguous).
    t.square_mm = io::yaml_util::AsBounded(io::yaml_util::Required(root, size_field, ""),
                                           size_field, 1e5);
    // Below a hundredth of a millimetre no board is printed, and the
    // calibration failed only after the solve (1e-300 mm squares).
    if (!(t.square_mm >= 0.01)) throw FieldError{size_field, "must be in [0.01, 1e5] mm"};
    if (t.type == TargetType::kCharuco) {
      t.marker_mm = io::yaml_util::AsBounded(
          io::yaml_util::Required(root, "marker_mm", ""), "marker_mm", 1e5);
      if (!(t.marker_mm >= 0.005) || !(t.marker_mm < t.square_mm))
        throw FieldError{"marker_mm", "must be positive and smaller than square_mm"};
      t.dictionary = io::yaml_util::AsString(
          io::yaml_util::Required(root, "dictionary", ""), "dictionary");
      const int id = ArucoDictionaryId(t.dictionary);
      if (id < 0)
        throw FieldError{"dictionary", "unknown ArUco dictionary '" + t.dictionary +
                                           "' (e.g. DICT_4X4_1000)"};
      const int markers = (t.cols * t.rows) / 2;
      if (markers > DictionarySize(id))
        throw FieldError{"dictionary", t.dictionary + " holds " +
                                           std::to_string(DictionarySize(id)) +
                                           " markers; a " + std::to_string(t.cols) +
                                           " x " + std::to_string(t.rows) +
                                           " board needs " + std::to_string(markers)};
    }
    return t;
  });
}

std::optional<CalibrationTarget> ReadTargetFile(const std::string& path,
                                                std::string* error) {
  const auto text = io::ReadTextFile(path, error);
  if (!text) return std::nullopt;
  return ParseTargetYaml(*text, path, error);
}

}  // namespace dockbench::calib

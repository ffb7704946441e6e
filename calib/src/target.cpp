#include "dockbench/calib/target.h"

#include "dockbench/pose/file_util.h"
#include "dockbench/pose/internal/yaml_util.h"

namespace dockbench {

std::vector<Eigen::Vector3d> CalibrationTarget::ObjectPoints() const {
  std::vector<Eigen::Vector3d> out;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) out.emplace_back(c * square_mm, r * square_mm, 0.0);
  return out;
}

std::optional<CalibrationTarget> ParseTargetYaml(const std::string& text, const std::string& source,
                                                 std::string* error) {
  using yaml_util::FieldError;
  return yaml_util::ParseReporting(source, error, [&]() {
    const YAML::Node root = yaml_util::LoadYaml(text);
    if (!root.IsMap()) throw FieldError{"(root)", "expected a mapping"};
    yaml_util::RejectUnknownKeys(root, {"type", "inner_corners", "square_mm"}, "");
    CalibrationTarget t;
    const std::string type = yaml_util::AsString(yaml_util::Required(root, "type", ""), "type");
    if (type != "chessboard")
      throw FieldError{"type", "unknown target type '" + type + "' (supported: chessboard)"};
    const YAML::Node corners = yaml_util::Required(root, "inner_corners", "");
    if (!corners.IsSequence() || corners.size() != 2)
      throw FieldError{"inner_corners", "expected [columns, rows]"};
    t.cols = yaml_util::AsInt(corners[0], "inner_corners[0]");
    t.rows = yaml_util::AsInt(corners[1], "inner_corners[1]");
    if (t.cols < 2 || t.rows < 2 || t.cols > 200 || t.rows > 200)
      throw FieldError{"inner_corners", "each count must be in [2, 200]"};
    if (t.cols == t.rows)
      throw FieldError{"inner_corners", "a square grid of corners is ambiguous under rotation; use a board with different counts"};
    t.square_mm = yaml_util::AsBounded(yaml_util::Required(root, "square_mm", ""), "square_mm", 1e5);
    if (!(t.square_mm > 0.0)) throw FieldError{"square_mm", "must be positive"};
    return t;
  });
}

std::optional<CalibrationTarget> ReadTargetFile(const std::string& path, std::string* error) {
  const auto text = ReadTextFile(path, error);
  if (!text) return std::nullopt;
  return ParseTargetYaml(*text, path, error);
}

}  // namespace dockbench

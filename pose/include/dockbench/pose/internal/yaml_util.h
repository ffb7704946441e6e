// Helpers for reading YAML fields with errors that name the field. Shared by
// the loaders of every dockbench library; not part of the stable API.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace dockbench::yaml_util {

// Thrown inside loaders only and turned into "<file>: <field>: <what>" at the
// loader's boundary; never escapes a public function.
struct FieldError {
  std::string field;
  std::string what;
};

inline YAML::Node Required(const YAML::Node& parent, const std::string& key,
                           const std::string& path) {
  if (!parent.IsMap()) throw FieldError{path, "expected a mapping"};
  YAML::Node node = parent[key];
  if (!node.IsDefined() || node.IsNull())
    throw FieldError{path.empty() ? key : path + "." + key, "missing"};
  return node;
}

inline double AsFinite(const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar()) throw FieldError{field, "expected a number"};
  double value;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    throw FieldError{field, "expected a number, got '" + node.Scalar() + "'"};
  }
  if (!std::isfinite(value)) throw FieldError{field, "must be finite"};
  return value;
}

inline int AsInt(const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar()) throw FieldError{field, "expected an integer"};
  try {
    return node.as<int>();
  } catch (const YAML::Exception&) {
    throw FieldError{field, "expected an integer, got '" + node.Scalar() + "'"};
  }
}

inline std::string AsString(const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar()) throw FieldError{field, "expected a string"};
  return node.Scalar();
}

inline std::vector<double> AsFiniteList(const YAML::Node& node, const std::string& field) {
  if (!node.IsSequence()) throw FieldError{field, "expected a list of numbers"};
  std::vector<double> out;
  for (std::size_t i = 0; i < node.size(); ++i)
    out.push_back(AsFinite(node[i], field + "[" + std::to_string(i) + "]"));
  return out;
}

// Loads YAML text; a syntax error becomes a FieldError naming line and column.
inline YAML::Node LoadYaml(const std::string& text) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw FieldError{"(syntax)", "malformed YAML at line " + std::to_string(e.mark.line + 1) +
                                     ", column " + std::to_string(e.mark.column + 1) + ": " +
                                     e.msg};
  }
}

inline std::string Format(const std::string& source, const FieldError& e) {
  return source + ": " + e.field + ": " + e.what;
}

}  // namespace dockbench::yaml_util

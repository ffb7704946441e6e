// Reading YAML fields with errors that name the field: the helpers every
// dockbench loader (camera, layout, target, study, survey, envelope) uses,
// public so that each library reads its files the same way.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "dockbench/io/seed.h"

namespace dockbench::io::yaml_util {

// Thrown inside loaders only and turned into "<file>: <field>: <what>" at the
// loader's boundary; never escapes a public function.
struct FieldError {
  std::string field;
  std::string what;
};

// The key is present with a non-null value.
inline bool HasValue(const YAML::Node& parent, const char* key) {
  return parent.IsMap() && parent[key].IsDefined() && !parent[key].IsNull();
}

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

inline std::uint64_t AsSeed(const YAML::Node& node, const std::string& field) {
  std::uint64_t seed = 0;
  if (!node.IsScalar() || !ParseSeed(node.Scalar(), &seed))
    throw FieldError{field, "expected an integer in [0, 2^64 - 1], got '" +
                                (node.IsScalar() ? node.Scalar() : "") + "'"};
  return seed;
}

inline std::string AsString(const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar()) throw FieldError{field, "expected a string"};
  return node.Scalar();
}

inline std::vector<double> AsFiniteList(const YAML::Node& node,
                                        const std::string& field) {
  if (!node.IsSequence()) throw FieldError{field, "expected a list of numbers"};
  std::vector<double> out;
  for (std::size_t i = 0; i < node.size(); ++i)
    out.push_back(AsFinite(node[i], field + "[" + std::to_string(i) + "]"));
  return out;
}

// yaml-cpp keeps every pair of a mapping but answers node["key"] with the
// first, so a key given twice would be silently half-ignored: refused
// instead, naming it. Walked with an explicit stack (no recursion on input depth).
inline void RejectDuplicateKeys(const YAML::Node& root) {
  std::vector<std::pair<YAML::Node, std::string>> stack = {{root, ""}};
  while (!stack.empty()) {
    auto [node, path] = stack.back();
    stack.pop_back();
    if (node.IsMap()) {
      std::unordered_set<std::string> seen;
      for (const auto& kv : node) {
        const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "(complex key)";
        const std::string field = path.empty() ? key : path + "." + key;
        if (!seen.insert(key).second)
          throw FieldError{field, "given twice (the second would be ignored)"};
        stack.push_back({kv.second, field});
      }
    } else if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i)
        stack.push_back({node[i], path + "[" + std::to_string(i) + "]"});
    }
  }
}

// Whether a traversal of the YAML text visits at most `limit` nodes, an
// alias counting as the node it names (computed from the parser's events,
// without expanding). Throws YAML::ParserException on malformed text.
bool ExpandsWithin(const std::string& text, std::uint64_t limit);

// Loads YAML text; a syntax error becomes a FieldError naming line and
// column, a key given twice one naming the key. Aliases that would expand
// the document beyond what its text could hold without them (a "billion
// laughs" file: every loader walks the tree, so the walk would take hours)
// are refused before it is walked.
inline YAML::Node LoadYaml(const std::string& text) {
  YAML::Node root;
  try {
    // Without aliases a document has at most one node per byte.
    const std::uint64_t limit = text.size() + 10000;
    if (!ExpandsWithin(text, limit))
      throw FieldError{"(aliases)", "YAML aliases expand the document to more than " +
                                        std::to_string(limit) +
                                        " nodes: not read (write the values out)"};
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw FieldError{"(syntax)", "malformed YAML at line " +
                                     std::to_string(e.mark.line + 1) + ", column " +
                                     std::to_string(e.mark.column + 1) + ": " + e.msg};
  }
  RejectDuplicateKeys(root);
  return root;
}

// Our own formats (layout, study, envelope) reject keys they do not know, so
// a misspelt option ("trails: 1000") is an error, not a silently ignored line.
inline void RejectUnknownKeys(const YAML::Node& map,
                              std::initializer_list<const char*> known,
                              const std::string& field) {
  if (!map.IsMap()) return;
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    bool ok = false;
    for (const char* k : known) ok = ok || key == k;
    if (ok) continue;
    std::string list;
    for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
    throw FieldError{field.empty() ? key : field + "." + key,
                     "unknown field (known: " + list + ")"};
  }
}

// A finite number no larger in magnitude than limit: guards the solvers
// against values whose squares overflow.
inline double AsBounded(const YAML::Node& node, const std::string& field, double limit) {
  const double v = AsFinite(node, field);
  if (std::abs(v) > limit)
    throw FieldError{field, "magnitude above " + std::to_string(limit)};
  return v;
}

inline std::string Format(const std::string& source, const FieldError& e) {
  return source + ": " + (e.field.empty() ? std::string() : e.field + ": ") + e.what;
}

// The boundary every loader shares: runs parse(), and turns a FieldError or a
// yaml-cpp exception into "<source>: <field>: <what>" in *error.
template <typename Parse>
auto ParseReporting(const std::string& source, std::string* error, Parse parse)
    -> std::optional<decltype(parse())> {
  try {
    return parse();
  } catch (const FieldError& e) {
    if (error) *error = Format(source, e);
  } catch (const YAML::Exception& e) {
    if (error) *error = source + ": " + e.what();
  }
  return std::nullopt;
}

}  // namespace dockbench::io::yaml_util

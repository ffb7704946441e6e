// Number formatting shared by the reports: fixed precision with "n/a" for
// non-finite values in Markdown, an empty field in CSV, null in JSON (JSON
// has no NaN): no successful run writes "nan" or "inf" anywhere.
#pragma once

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace dockbench::io::report_format {

inline std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

// The same for a CSV field: empty when not finite (no "nan" in any output).
inline std::string CsvFixed(double v, int digits) {
  return std::isfinite(v) ? Fixed(v, digits) : std::string();
}

inline nlohmann::json Number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace dockbench::io::report_format

// Number formatting for the tables the benchmarks write (--markdown).
#pragma once

#include <sstream>
#include <string>

namespace dockbench::bench {

inline std::string Fixed(double v, int digits) {
  std::ostringstream ss;
  ss.setf(std::ios::fixed);
  ss.precision(digits);
  ss << v;
  return ss.str();
}

}  // namespace dockbench::bench

// The envelope's summaries: a quantile (the smallest value with at least
// q of the values at or below it, NaN of none) and a root mean square.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace dockbench::layout::internal {

inline double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t k = static_cast<std::size_t>(std::ceil(q * v.size()));
  return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
}

inline double Rms(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s / v.size());
}

}  // namespace dockbench::layout::internal

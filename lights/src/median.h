// The upper median (private to the lights library): the value at index
// n / 2 of v in sorted order, v reordered. v must not be empty.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace dockbench::lights::internal {

template <typename T>
double UpperMedian(std::vector<T>* v) {
  auto mid = v->begin() + static_cast<std::ptrdiff_t>(v->size() / 2);
  std::nth_element(v->begin(), mid, v->end());
  return static_cast<double>(*mid);
}

}  // namespace dockbench::lights::internal

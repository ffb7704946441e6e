// Points hashed into cubic cells, shared by the layout checks of pose/
// (the symmetry search, coinciding lights); internal to the library.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace dockbench::internal {

// Points hashed into cubic cells: Near() gives the indices of the points in
// the 27 cells around a position (every point within one cell size).
class CellGrid {
 public:
  CellGrid(const std::vector<Eigen::Vector3d>& points, double cell)
      : cell_(std::max(cell, 1e-6)) {
    for (int i = 0; i < static_cast<int>(points.size()); ++i)
      cells_[Key(points[i])].push_back(i);
  }
  void Near(const Eigen::Vector3d& p, std::vector<int>* out) const {
    out->clear();
    const auto k = Key(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it != cells_.end())
            out->insert(out->end(), it->second.begin(), it->second.end());
        }
  }

 private:
  std::array<std::int64_t, 3> Key(const Eigen::Vector3d& p) const {
    std::array<std::int64_t, 3> k;
    for (int a = 0; a < 3; ++a)
      k[a] = static_cast<std::int64_t>(std::floor(std::clamp(p[a] / cell_, -1e15, 1e15)));
    return k;
  }
  double cell_;
  struct KeyHash {
    std::size_t operator()(const std::array<std::int64_t, 3>& k) const {
      const auto u = [](std::int64_t v) {
        return static_cast<std::uint64_t>(v);
      };  // wraps, no overflow
      return static_cast<std::size_t>(u(k[0]) * 73856093u ^ u(k[1]) * 19349663u ^
                                      u(k[2]) * 83492791u);
    }
  };
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<int>, KeyHash> cells_;
};

}  // namespace dockbench::internal

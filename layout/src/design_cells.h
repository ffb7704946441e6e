// The envelope's cells as a design scores them, through one of its cameras:
// each cell's nominal camera pose, whether the placement's outer circle fits its image (a
// cruise cell) or not (the final approach), and the bound from the lights detected there.
#pragma once

#include <vector>

#include "dockbench/layout/design_spec.h"
#include "dockbench/pose/rigid3.h"

namespace dockbench::layout::internal {

struct CellBound {
  int detected = 0;
  bool valid = false;  // >= 4 lights detected and a bound
  double rotation_deg = 0.0, position_mm = 0.0;
};

class DesignCells {
 public:
  DesignCells(const DesignProblem& problem, int camera);
  const CameraModel& camera() const { return camera_; }
  int size() const { return static_cast<int>(poses_.size()); }
  bool cruise(int cell) const { return cruise_[cell]; }
  int cruise_count() const { return cruise_count_; }
  int final_count() const { return size() - cruise_count_; }
  double farthest_mm() const { return farthest_mm_; }
  // The cells the objective is taken over: the cruise cells, or every cell
  // when the circle fits none.
  bool counts(int cell) const { return cruise_count_ == 0 || cruise_[cell]; }
  CellBound Bound(const Layout& layout, int cell) const;
  // A smooth count of the lights in the cell's image: each light weighs
  // the logistic of its distance inside the image border over scale_px
  // (1/2 on the border), so that a refinement feels a light approach the
  // frame before it enters it.
  double SoftInView(const Layout& layout, int cell, double scale_px) const;
  // The spec's objective over the counted cells (95th percentile, infinite
  // cells included); rotation and position percentiles beside it.
  double Objective(const Layout& layout, double* rotation_p95_deg = nullptr,
                   double* position_p95_mm = nullptr) const;

 private:
  const DesignProblem& problem_;
  const CameraModel& camera_;
  std::vector<Rigid3d> poses_;
  std::vector<bool> cruise_;
  int cruise_count_ = 0;
  double farthest_mm_ = 0.0;
};

// Every camera's cells; a layout serves as well as its worst camera.
std::vector<DesignCells> CellsOfEveryCamera(const DesignProblem& problem);
double WorstObjective(const std::vector<DesignCells>& cameras, const Layout& layout,
                      double* rotation_p95_deg = nullptr,
                      double* position_p95_mm = nullptr);
// The fewest pixels per millimetre at a distance: the cameras' smallest fx.
double SmallestFocalPx(const DesignProblem& problem);

}  // namespace dockbench::layout::internal

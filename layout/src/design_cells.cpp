#include "design_cells.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dockbench/layout/check.h"
#include "dockbench/layout/detectability.h"
#include "dockbench/pose/covariance.h"
#include "stats.h"

namespace dockbench::layout::internal {

DesignCells::DesignCells(const DesignProblem& problem, int camera)
    : problem_(problem), camera_(problem.cameras[camera]) {
  const Envelope& e = problem.envelope;
  for (double d : e.distances_m)
    for (double b : e.bearings_deg)
      for (double el : e.elevations_deg) {
        const Rigid3d pose = CellCamFromStation(d, b, el);
        // The outer circle in 5 deg steps, in the ring plane.
        bool fits = true;
        for (int k = 0; k < 72 && fits; ++k) {
          const double t = 2.0 * M_PI * k / 72;
          const Eigen::Vector3d p(problem.spec.max_radius_mm * std::cos(t),
                                  problem.spec.max_radius_mm * std::sin(t), 0.0);
          const auto px = Project(camera_, pose * p);
          fits = px && camera_.InImage(*px);
        }
        poses_.push_back(pose);
        cruise_.push_back(fits);
        cruise_count_ += fits;
      }
  farthest_mm_ = 1000.0 * *std::max_element(e.distances_m.begin(), e.distances_m.end());
}

CellBound DesignCells::Bound(const Layout& layout, int cell) const {
  CellBound b;
  const Detectability d = EvaluateDetectability(
      camera_, layout, poses_[cell], problem_.envelope, problem_.envelope.water.front());
  std::vector<Eigen::Vector3d> seen;
  for (std::size_t i = 0; i < layout.landmarks.size(); ++i)
    if (d.light_detected[i]) seen.push_back(layout.landmarks[i].position_in_station_mm);
  b.detected = static_cast<int>(seen.size());
  if (b.detected < 4) return b;
  const PoseCovariance bound =
      CramerRaoBound(camera_, seen, poses_[cell], problem_.envelope.pixel_sigma_px);
  if (!bound.valid) return b;
  b.valid = true;
  b.rotation_deg = bound.rotation_rms_rad * 180.0 / M_PI;
  b.position_mm = bound.position_rms_mm;
  return b;
}

double DesignCells::SoftInView(const Layout& layout, int cell, double scale_px) const {
  const CameraModel& cam = camera_;
  double count = 0.0;
  for (const auto& l : layout.landmarks) {
    const auto px = Project(cam, poses_[cell] * l.position_in_station_mm);
    if (!px) continue;
    const double inside = std::min({px->x() + 0.5, cam.width_px - 0.5 - px->x(),
                                    px->y() + 0.5, cam.height_px - 0.5 - px->y()});
    count += 1.0 / (1.0 + std::exp(-inside / scale_px));
  }
  return count;
}

double DesignCells::Objective(const Layout& layout, double* rotation_p95_deg,
                              double* position_p95_mm) const {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> rot, pos;
  for (int c = 0; c < size(); ++c) {
    if (!counts(c)) continue;
    const CellBound b = Bound(layout, c);
    rot.push_back(b.valid ? b.rotation_deg : inf);
    pos.push_back(b.valid ? b.position_mm : inf);
  }
  const double r = Quantile(rot, 0.95), p = Quantile(pos, 0.95);
  if (rotation_p95_deg) *rotation_p95_deg = r;
  if (position_p95_mm) *position_p95_mm = p;
  return problem_.spec.objective == DesignObjective::kRotationP95 ? r : p;
}

std::vector<DesignCells> CellsOfEveryCamera(const DesignProblem& problem) {
  std::vector<DesignCells> cells;
  for (std::size_t k = 0; k < problem.cameras.size(); ++k)
    cells.emplace_back(problem, static_cast<int>(k));
  return cells;
}

double WorstObjective(const std::vector<DesignCells>& cameras, const Layout& layout,
                      double* rotation_p95_deg, double* position_p95_mm) {
  double worst = -1.0, rot = -1.0, pos = -1.0;
  for (const auto& c : cameras) {
    double r = 0, p = 0;
    worst = std::max(worst, c.Objective(layout, &r, &p));
    rot = std::max(rot, r);
    pos = std::max(pos, p);
  }
  if (rotation_p95_deg) *rotation_p95_deg = rot;
  if (position_p95_mm) *position_p95_mm = pos;
  return worst;
}

double SmallestFocalPx(const DesignProblem& problem) {
  double f = std::numeric_limits<double>::infinity();
  for (const auto& c : problem.cameras) f = std::min(f, c.fx_px);
  return f;
}

}  // namespace dockbench::layout::internal

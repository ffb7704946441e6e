#include "dockbench/pose/layout.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include "cell_grid.h"

namespace dockbench {
namespace {

// Two landmarks no farther apart than min_separation_mm, the first (in
// index order) of the later one, found through the symmetry search's cell
// grid (about one landmark a cell) in O(n) for a spread layout instead of
// comparing every pair.
std::optional<std::pair<std::size_t, std::size_t>> CoincidingPair(
    const std::vector<Landmark>& landmarks, double min_separation_mm) {
  if (landmarks.size() < 2) return std::nullopt;
  std::vector<Eigen::Vector3d> points;
  for (const auto& l : landmarks) points.push_back(l.position_in_station_mm);
  Eigen::Vector3d lo = points[0], hi = lo;
  for (const auto& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double extent = (hi - lo).maxCoeff();
  // Cells no smaller than the separation, so the 27 around a light hold
  // every light that close.
  const internal::CellGrid grid(
      points, std::max(min_separation_mm,
                       extent / std::cbrt(static_cast<double>(points.size()))));
  std::vector<int> near;
  for (std::size_t i = 0; i < points.size(); ++i) {
    grid.Near(points[i], &near);
    std::optional<std::size_t> first;
    for (int j : near)
      if (static_cast<std::size_t>(j) < i &&
          (!first || static_cast<std::size_t>(j) < *first) &&
          (points[j] - points[i]).norm() <= min_separation_mm)
        first = static_cast<std::size_t>(j);
    if (first) return std::make_pair(*first, i);
  }
  return std::nullopt;
}

}  // namespace

int Layout::IndexOf(int id) const {
  for (std::size_t i = 0; i < landmarks.size(); ++i)
    if (landmarks[i].id == id) return static_cast<int>(i);
  return -1;
}

std::vector<Eigen::Vector3d> Layout::Positions() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(landmarks.size());
  for (const auto& l : landmarks) out.push_back(l.position_in_station_mm);
  return out;
}

bool Layout::Validate(std::string* error, double min_separation_mm) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (landmarks.size() > kMaxLandmarks)
    return fail("landmarks: " + std::to_string(landmarks.size()) +
                " landmarks, more than the " + std::to_string(kMaxLandmarks) +
                " a layout may have");
  if (landmarks.size() < 4)
    return fail("landmarks: a pose needs at least 4 landmarks, layout has " +
                std::to_string(landmarks.size()));
  std::set<int> ids;
  for (const auto& l : landmarks) {
    if (!ids.insert(l.id).second)
      return fail("landmarks: duplicate id " + std::to_string(l.id));
    if (!l.position_in_station_mm.allFinite())
      return fail("landmarks[id " + std::to_string(l.id) +
                  "].position_mm: must be finite");
  }
  const auto pair = CoincidingPair(landmarks, min_separation_mm);
  if (pair)
    return fail("landmarks: ids " + std::to_string(landmarks[pair->first].id) + " and " +
                std::to_string(landmarks[pair->second].id) + " coincide");
  // Collinear: the second principal direction carries no spread.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& l : landmarks) mean += l.position_in_station_mm;
  mean /= static_cast<double>(landmarks.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& l : landmarks) {
    const Eigen::Vector3d d = l.position_in_station_mm - mean;
    scatter += d * d.transpose();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(scatter);
  const auto s = svd.singularValues();
  if (!(s(1) > 1e-12 * s(0))) return fail("landmarks: all landmarks lie on one line");
  return true;
}

double OffEmissionAxisDeg(const Landmark& light,
                          const Eigen::Vector3d& camera_in_station_mm) {
  const Eigen::Vector3d to_camera =
      (camera_in_station_mm - light.position_in_station_mm).normalized();
  return std::acos(std::clamp(-to_camera.z(), -1.0, 1.0)) * 180.0 / M_PI;
}

std::string LayoutUnitWarning(const Layout& layout) {
  if (layout.landmarks.empty()) return "";
  Eigen::Vector3d lo = layout.landmarks[0].position_in_station_mm, hi = lo;
  for (const auto& l : layout.landmarks) {
    lo = lo.cwiseMin(l.position_in_station_mm);
    hi = hi.cwiseMax(l.position_in_station_mm);
  }
  const double span_mm = (hi - lo).norm();
  if (span_mm >= 20.0) return "";
  std::ostringstream why;
  why << "the lights lie within " << span_mm
      << " mm of one another: positions are read in millimetres (a layout in "
         "metres?)";
  return why.str();
}

Layout MakeRingLayout(int n, double radius_mm, double start_angle_deg) {
  Layout layout;
  layout.name = "ring-" + std::to_string(n);
  for (int k = 0; k < n; ++k) {
    const double a = (start_angle_deg + 360.0 * k / n) * M_PI / 180.0;
    Landmark l;
    l.id = k;
    l.position_in_station_mm =
        Eigen::Vector3d(radius_mm * std::cos(a), radius_mm * std::sin(a), 0.0);
    layout.landmarks.push_back(l);
  }
  return layout;
}

Layout MakePaperStationLayout() {
  Layout layout = MakeRingLayout(8, 600.0, 0.0);
  layout.name = "paper-station";
  for (auto& l : layout.landmarks) l.colour = "blue";
  return layout;
}

LayoutPlane FitLayoutPlane(const std::vector<Eigen::Vector3d>& points_mm,
                           double tolerance_mm) {
  LayoutPlane plane;
  if (points_mm.empty()) return plane;
  for (const auto& p : points_mm) plane.centroid_mm += p;
  plane.centroid_mm /= static_cast<double>(points_mm.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : points_mm) {
    const Eigen::Vector3d d = p - plane.centroid_mm;
    scatter += d * d.transpose();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(scatter, Eigen::ComputeFullU);
  plane.normal = svd.matrixU().col(2);
  for (const auto& p : points_mm)
    plane.max_distance_mm = std::max(plane.max_distance_mm,
                                     std::abs(plane.normal.dot(p - plane.centroid_mm)));
  plane.planar = plane.max_distance_mm <= tolerance_mm;
  return plane;
}

}  // namespace dockbench

#include "dockbench/pose/layout.h"

#include <Eigen/SVD>
#include <cmath>
#include <set>
#include <sstream>

namespace dockbench {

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
  for (std::size_t i = 0; i < landmarks.size(); ++i)
    for (std::size_t j = i + 1; j < landmarks.size(); ++j)
      if ((landmarks[i].position_in_station_mm - landmarks[j].position_in_station_mm)
              .norm() <= min_separation_mm)
        return fail("landmarks: ids " + std::to_string(landmarks[i].id) + " and " +
                    std::to_string(landmarks[j].id) + " coincide");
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

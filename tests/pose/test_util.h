// Shared helpers for the pose tests: synthetic scenes and pose comparison.
#pragma once

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "dockbench/pose/camera.h"
#include "dockbench/pose/dome_port.h"
#include "dockbench/pose/flat_port.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/rigid3.h"
#include "dockbench/pose/synthetic.h"
#include "test_random.h"

namespace dockbench::testing {

// A seed per test, derived from its name (test_random.h).
inline std::mt19937_64 TestRng() { return test_random::TestRng(); }

// ProjectPoint's derivative (on ceres::Jet) against central differences of
// Project at X, to rel_tol of each entry (ports solve for a refraction
// point: the derivative comes through its implicit function).
inline ::testing::AssertionResult ProjectionDerivativeMatches(const CameraModel& camera,
                                                              const Eigen::Vector3d& X,
                                                              double rel_tol) {
  using Jet = ceres::Jet<double, 3>;
  const Jet Xj[3] = {Jet(X.x(), 0), Jet(X.y(), 1), Jet(X.z(), 2)};
  Jet px[2];
  const auto value = Project(camera, X);
  if (!ProjectPoint(camera, Xj, px) || !value)
    return ::testing::AssertionFailure() << "no projection";
  if (std::abs(px[0].a - value->x()) > 1e-12 || std::abs(px[1].a - value->y()) > 1e-12)
    return ::testing::AssertionFailure() << "the Jet's value differs from Project's";
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e(k) = 1e-3;
    const Eigen::Vector2d d = (*Project(camera, X + e) - *Project(camera, X - e)) / 2e-3;
    for (int r = 0; r < 2; ++r)
      if (std::abs(px[r].v[k] - d(r)) > rel_tol * std::abs(d(r)) + 1e-9)
        return ::testing::AssertionFailure()
               << "d pixel[" << r << "] / dX[" << k << "]: " << px[r].v[k]
               << " vs differences " << d(r);
  }
  return ::testing::AssertionSuccess();
}

inline CameraModel TestCamera() { return MakePinholeCamera(1000.0, 1280, 960); }

// The ports the pose tests put in front of their cameras: a flat port 25 mm
// from the centre, glass_mm of glass (index 1.49), tilted; and the dome of
// fixtures/ports/dome_port_set.yaml (radii 43.552 and 47.302 mm) with the
// camera offset_mm from its centre.
inline FlatPort TestFlatPort(double glass_mm, double tilt_x_deg, double tilt_y_deg) {
  FlatPort port;
  port.distance_mm = 25.0;
  port.tilt_x_deg = tilt_x_deg;
  port.tilt_y_deg = tilt_y_deg;
  port.glass_thickness_mm = glass_mm;
  port.glass_index = 1.49;
  port.water_index = 1.339;
  return port;
}
inline DomePort TestDomePort(const Eigen::Vector3d& offset_mm) {
  DomePort dome;
  dome.inner_radius_mm = 43.552;
  dome.outer_radius_mm = 47.302;
  dome.glass_index = 1.495;
  dome.water_index = 1.333;
  dome.camera_offset_mm = offset_mm;
  return dome;
}

// Relative errors of a pose against ground truth; NaN never passes.
inline ::testing::AssertionResult PoseNear(const Rigid3d& truth, const Rigid3d& estimate,
                                           double rot_tol_rad, double rel_t_tol) {
  const double rot = RotationDistanceRad(truth.rotation, estimate.rotation);
  const double rel_t =
      (truth.translation - estimate.translation).norm() / truth.translation.norm();
  if (rot <= rot_tol_rad && rel_t <= rel_t_tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "rotation error " << rot << " rad (tol " << rot_tol_rad
         << "), relative translation error " << rel_t << " (tol " << rel_t_tol << ")";
}

inline std::vector<Eigen::Vector2d> Normalize(const std::vector<Eigen::Vector2d>& pixels,
                                              const CameraModel& camera) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : pixels) out.push_back(Unproject(camera, p).normalized);
  return out;
}

inline std::vector<Eigen::Vector3d> RandomPoints(std::mt19937_64* rng, int n, bool planar,
                                                 double half_extent_mm = 1000.0) {
  std::uniform_real_distribution<double> u(-half_extent_mm, half_extent_mm);
  std::vector<Eigen::Vector3d> out;
  // Braced: its elements are drawn left to right (a call's arguments are
  // evaluated in an unspecified order, and gcc and clang differ).
  for (int i = 0; i < n; ++i)
    out.push_back(Eigen::Vector3d{u(*rng), u(*rng), planar ? 0.0 : u(*rng)});
  return out;
}

}  // namespace dockbench::testing

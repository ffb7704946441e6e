#include "dockbench/pose/symmetry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <set>
#include <unordered_map>

#include "cell_grid.h"
#include "dockbench/pose/rigid3.h"

namespace dockbench {
namespace {

// Orthonormal frame from two non-parallel vectors.
Eigen::Matrix3d FrameOf(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d u = a.normalized();
  const Eigen::Vector3d v = (b - b.dot(u) * u).normalized();
  Eigen::Matrix3d f;
  f << u, v, u.cross(v);
  return f;
}

// The lights about their centroid; returns the centroid.
Eigen::Vector3d Centred(const Layout& layout, std::vector<Eigen::Vector3d>* q) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& l : layout.landmarks) centroid += l.position_in_station_mm;
  centroid /= static_cast<double>(layout.landmarks.size());
  q->clear();
  for (const auto& l : layout.landmarks)
    q->push_back(l.position_in_station_mm - centroid);
  return centroid;
}

// Two reference lights spanning a plane through the centroid: the one
// farthest out, and the one least parallel to it (*b = -1: all on a line).
void ReferencePair(const std::vector<Eigen::Vector3d>& q, int* a, int* b) {
  const int n = static_cast<int>(q.size());
  *a = 0;
  for (int i = 1; i < n; ++i)
    if (q[i].norm() > q[*a].norm()) *a = i;
  *b = -1;
  double best = 0.0;
  for (int i = 0; i < n; ++i) {
    const double c = q[*a].cross(q[i]).norm();
    if (c > best) best = c, *b = i;
  }
}

std::string Mm(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f", v);
  return buf;
}

}  // namespace

SymmetryReport FindLayoutSymmetries(const Layout& layout, double tolerance_mm) {
  SymmetryReport report;
  for (const auto& lm : layout.landmarks) report.light_ids.push_back(lm.id);
  report.tolerance_mm = tolerance_mm;
  const int n = static_cast<int>(layout.landmarks.size());
  if (n < 2) {
    report.explanation = "fewer than two lights: nothing to relabel";
    return report;
  }
  std::vector<Eigen::Vector3d> q;
  report.centroid_mm = Centred(layout, &q);
  int a = 0, b = -1;
  ReferencePair(q, &a, &b);
  if (b < 0) {
    report.explanation = "the lights lie on one line: no labeling is fixed by them";
    report.correspondence_ambiguous = true;
    return report;  // Validate rejects such a layout
  }
  if (!(q[a].norm() > tolerance_mm)) {
    // Every light within the tolerance of the centre: any relabeling fits.
    report.explanation = "every light lies within the tolerance (" + Mm(tolerance_mm) +
                         " mm) of the centre, so any relabeling explains an image; "
                         "positions are millimetres: is the layout in metres?";
    report.correspondence_ambiguous = true;
    return report;
  }
  const Eigen::Matrix3d F = FrameOf(q[a], q[b]);
  // Matching a rotated light to its nearest light through a grid of cells
  // twice the tolerance wide: linear in the lights per candidate rotation, so
  // a ring of 1000 lights is checked in seconds, not minutes.
  const internal::CellGrid grid(q, 2.0 * tolerance_mm);
  std::set<std::vector<int>> seen, seen_coarse;
  for (int ia = 0; ia < n; ++ia) {
    if (std::abs(q[ia].norm() - q[a].norm()) > tolerance_mm) continue;
    for (int ib = 0; ib < n; ++ib) {
      if (ib == ia || std::abs(q[ib].norm() - q[b].norm()) > tolerance_mm) continue;
      if (std::abs((q[ia] - q[ib]).norm() - (q[a] - q[b]).norm()) > tolerance_mm)
        continue;
      if (q[ia].cross(q[ib]).norm() < 1e-9 * q[a].norm() * q[b].norm()) continue;
      const Eigen::Matrix3d R = FrameOf(q[ia], q[ib]) * F.transpose();
      // Keep the side the lights shine from (station -z stays towards -z).
      if (R(2, 2) <= 0.0) continue;
      // Match with twice the tolerance, fit the rotation to all matches
      // (the reference pair alone may sit off by up to the tolerance), then
      // match again with the tolerance itself.
      auto match_all = [&](const Eigen::Matrix3d& rot, double tol, std::vector<int>* perm,
                           double* worst) {
        perm->assign(n, -1);
        *worst = 0.0;
        std::vector<bool> used(n, false);
        std::vector<int> near;
        for (int i = 0; i < n; ++i) {
          const Eigen::Vector3d image = rot * q[i];
          grid.Near(image, &near);  // every light within 2 x tolerance
          // The nearest unused light within tol; of equal ones the highest index.
          int match = -1;
          double dmin = tol;
          for (int j : near) {
            const double d = (q[j] - image).norm();
            if (!used[j] && (d < dmin || (d == dmin && j > match))) dmin = d, match = j;
          }
          if (match < 0) return false;
          used[match] = true;
          (*perm)[i] = match;
          *worst = std::max(*worst, dmin);
        }
        return true;
      };
      LayoutSymmetry s;
      std::vector<int> coarse;
      double worst = 0.0;
      bool ok = match_all(R, 2.0 * tolerance_mm, &coarse, &worst);
      // The refined rotation depends on the coarse matching alone: one seen
      // before gives a relabeling already listed (or refused).
      if (ok && !seen_coarse.insert(coarse).second) continue;
      if (ok) {
        Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
        for (int i = 0; i < n; ++i) cov += q[coarse[i]] * q[i].transpose();
        s.rotation = NearestRotation(cov);
        ok = s.rotation(2, 2) > 0.0 &&
             match_all(s.rotation, tolerance_mm, &s.permutation, &s.max_residual_mm);
      }
      if (!ok) continue;
      bool identity = true;
      for (int i = 0; i < n; ++i) identity = identity && s.permutation[i] == i;
      if (identity || !seen.insert(s.permutation).second) continue;
      s.angle_deg = AngleAxisFromRotation(NearestRotation(R)).norm() * 180.0 / M_PI;
      s.attributes_match = true;
      for (int i = 0; i < n; ++i) {
        const auto& from = layout.landmarks[i];
        const auto& to = layout.landmarks[s.permutation[i]];
        s.attributes_match =
            s.attributes_match && from.colour == to.colour && from.group == to.group;
      }
      report.symmetries.push_back(s);
    }
  }
  std::sort(report.symmetries.begin(), report.symmetries.end(),
            [](const LayoutSymmetry& x, const LayoutSymmetry& y) {
              return x.angle_deg < y.angle_deg;
            });
  for (const auto& s : report.symmetries) report.surviving += s.attributes_match;
  report.correspondence_ambiguous = report.surviving > 0;
  if (report.symmetries.empty())
    report.explanation = "no rotation maps the layout onto itself within " +
                         Mm(tolerance_mm) + " mm: the geometry fixes the labeling";
  else if (report.surviving == 0)
    report.explanation =
        std::to_string(report.symmetries.size()) +
        " geometric symmetries, all broken by the lights' attributes (colour/group)";
  else
    report.explanation =
        std::to_string(report.surviving) +
        " relabelings explain an image as well as the true one: distinguish a "
        "light (colour or size), or add or offset one";
  return report;
}

RelabelingMargin NearestRelabeling(const Layout& layout, bool attributes_must_match) {
  RelabelingMargin best;
  best.margin_mm = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(layout.landmarks.size());
  if (n < 3) return best;
  std::vector<Eigen::Vector3d> q;
  Centred(layout, &q);
  int a = 0, b = -1;
  ReferencePair(q, &a, &b);
  if (b < 0) return best;
  auto same = [&](int i, int j) {
    const auto &x = layout.landmarks[i], &y = layout.landmarks[j];
    return !attributes_must_match || (x.colour == y.colour && x.group == y.group);
  };
  const Eigen::Matrix3d F = FrameOf(q[a], q[b]);
  std::vector<int> perm(n);
  std::vector<bool> used(n);
  // Every pair the reference pair could be carried onto: a relabeling is
  // fixed by where two non-parallel lights go.
  for (int ia = 0; ia < n; ++ia) {
    for (int ib = 0; ib < n; ++ib) {
      if (ib == ia || !same(a, ia) || !same(b, ib)) continue;
      if (q[ia].cross(q[ib]).norm() < 1e-9 * q[a].norm() * q[b].norm()) continue;
      Eigen::Matrix3d R = FrameOf(q[ia], q[ib]) * F.transpose();
      if (R(2, 2) <= 0.0) continue;
      // Each light taken for the nearest unused one it can be.
      std::fill(used.begin(), used.end(), false);
      bool complete = true;
      for (int i = 0; i < n && complete; ++i) {
        const Eigen::Vector3d image = R * q[i];
        int match = -1;
        double dmin = std::numeric_limits<double>::infinity();
        for (int j = 0; j < n; ++j) {
          const double d = (q[j] - image).norm();
          if (!used[j] && same(i, j) && d < dmin) dmin = d, match = j;
        }
        complete = match >= 0;
        if (complete) used[match] = true, perm[i] = match;
      }
      if (!complete) continue;
      bool identity = true;
      for (int i = 0; i < n; ++i) identity = identity && perm[i] == i;
      if (identity) continue;
      // A rotation keeps lengths: a relabeling that takes a light to one at
      // a distance from the centroid that differs by the best margin or
      // more cannot beat it.
      bool may_beat = true;
      for (int i = 0; i < n && may_beat; ++i)
        may_beat = std::abs(q[i].norm() - q[perm[i]].norm()) < best.margin_mm;
      if (!may_beat) continue;
      // The rotation that best carries the lights onto this relabeling.
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (int i = 0; i < n; ++i) cov += q[perm[i]] * q[i].transpose();
      R = NearestRotation(cov);
      if (R(2, 2) <= 0.0) continue;
      double worst = 0.0;
      for (int i = 0; i < n && worst < best.margin_mm; ++i)
        worst = std::max(worst, (R * q[i] - q[perm[i]]).norm());
      if (worst < best.margin_mm) {
        best.margin_mm = worst;
        best.permutation = perm;
        best.angle_deg = AngleAxisFromRotation(R).norm() * 180.0 / M_PI;
      }
    }
  }
  return best;
}

}  // namespace dockbench

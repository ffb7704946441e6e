// Symmetries of a landmark layout: the proper rotations about the layout's
// centroid that map the lights onto each other (keeping the side they shine
// from), i.e. the relabelings geometry alone cannot tell apart. A symmetry
// survives when the lights' attributes (colour, group) match under it too.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dockbench/pose/layout.h"

namespace dockbench {

struct LayoutSymmetry {
  std::vector<int> permutation;  // light i maps onto light permutation[i] (indices)
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double angle_deg = 0.0;
  double max_residual_mm = 0.0;  // worst distance of a mapped light to its image
  bool attributes_match = false;
};

struct SymmetryReport {
  double tolerance_mm = 0.0;
  Eigen::Vector3d centroid_mm = Eigen::Vector3d::Zero();  // the rotations' centre
  std::vector<LayoutSymmetry> symmetries;                 // non-identity ones, geometric
  int surviving = 0;  // of those, attributes matching too
  // More than one labeling explains an image equally well.
  bool correspondence_ambiguous = false;
  std::string explanation;
  std::vector<int> light_ids;  // the layout's ids, by index: what reports print
};

// tolerance_mm: how far a mapped light may be from its image and still count.
SymmetryReport FindLayoutSymmetries(const Layout& layout, double tolerance_mm);

// How near the layout comes to a symmetry: over the proper rotations about
// the centroid that carry the lights onto a relabeling of themselves (the
// side they shine from kept), the smallest worst distance of a carried light
// from the light it is taken for. An image of the station can be explained
// by that relabeling with no pixel further off than this distance's
// projection, so a layout designer keeps it above the noise.
struct RelabelingMargin {
  double margin_mm = 0.0;        // infinity when no rotation relabels the lights
  std::vector<int> permutation;  // of that nearest relabeling (indices)
  double angle_deg = 0.0;
};
// attributes_must_match: only relabelings that keep each light's colour
// and group count (the colours are a cue the detector reads).
RelabelingMargin NearestRelabeling(const Layout& layout, bool attributes_must_match);

}  // namespace dockbench

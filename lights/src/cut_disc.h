// The centre of a light cut by the image's edge (private to the detector):
// a circle fitted to the blob's outline where the outline is the light's,
// not the edge's. docs/lights.md, "A light cut by the edge".
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace dockbench::lights::internal {

// The edges of the live region a blob touches, and the edge lines (half a
// pixel outside the last live column, row) in crop coordinates.
struct CutEdges {
  bool left = false, top = false, right = false, bottom = false;
  double u = 0.0, v = 0.0;
  bool across_u() const { return left || right; }
  bool across_v() const { return top || bottom; }
};

struct CutDiscFit {
  bool ok = false;  // false: too little outline, or no plausible circle
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  // crop pixels
  double radius_px = 0.0;
  // The centre's sigma per axis from the fit (its residuals, and how much
  // of the circle the outline spans).
  Eigen::Vector2d sigma_px = Eigen::Vector2d::Zero();
};

// labels: the crop's components, k the blob's label, box its bounding box in
// the crop. The outline is the boundary between the blob's pixels and the
// rest, each point half a pixel out from a boundary pixel; the points across
// a cut edge are the edge's and are left out. The circle is the algebraic
// (Kasa) least-squares fit to the rest: a thresholded light is a disc
// whatever its profile, so the outline that survives the cut still says
// where its centre is, which the cut blob's centroid (pulled inwards by
// 4 r / 3 pi for a half disc) does not.
CutDiscFit FitCutDisc(const cv::Mat& labels, int k, const cv::Rect& box,
                      const CutEdges& edges);

}  // namespace dockbench::lights::internal

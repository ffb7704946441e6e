#include "cut_disc.h"

#include <Eigen/QR>
#include <cmath>
#include <vector>

namespace dockbench::lights::internal {
namespace {

// Fewer outline points than this leave a circle undetermined by pixels that
// each place the outline only to a pixel.
constexpr int kMinOutlinePoints = 12;
// A digital outline's points are each off the true circle by up to half a
// pixel; their residuals' RMS is not below that quantisation's 1/sqrt(12).
constexpr double kQuantisationPx = 0.2887;
// A disc's outline lies within a pixel of its circle; a blob whose outline
// does not (a sliver of rim, a merged structure) keeps its centroid.
constexpr double kMaxOutlineResidualPx = 1.0;

bool Outside(const CutEdges& e, double u, double v) {
  return (e.left && u < e.u) || (e.right && u > e.u) || (e.top && v < e.v) ||
         (e.bottom && v > e.v);
}

}  // namespace

CutDiscFit FitCutDisc(const cv::Mat& labels, int k, const cv::Rect& box,
                      const CutEdges& edges) {
  CutDiscFit fit;
  std::vector<Eigen::Vector2d> points;
  const int du[4] = {-1, 1, 0, 0}, dv[4] = {0, 0, -1, 1};
  for (int r = box.y; r < box.y + box.height; ++r)
    for (int c = box.x; c < box.x + box.width; ++c) {
      if (labels.at<int>(r, c) != k) continue;
      for (int i = 0; i < 4; ++i) {
        const int rn = r + dv[i], cn = c + du[i];
        const bool inside_crop =
            rn >= 0 && cn >= 0 && rn < labels.rows && cn < labels.cols;
        if (inside_crop && labels.at<int>(rn, cn) == k) continue;
        if (Outside(edges, cn, rn)) continue;  // the cut, not the light's outline
        points.emplace_back(c + 0.5 * du[i], r + 0.5 * dv[i]);
      }
    }
  const int n = static_cast<int>(points.size());
  if (n < kMinOutlinePoints) return fit;
  // Centred on the points' mean, so that the normal equations stay well
  // conditioned at any place in the image.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= n;
  Eigen::MatrixXd a(n, 3);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d q = points[i] - mean;
    a.row(i) << q.x(), q.y(), 1.0;
    b[i] = -q.squaredNorm();
  }
  const Eigen::Vector3d x = a.colPivHouseholderQr().solve(b);
  const Eigen::Vector2d centre = -0.5 * x.head<2>();
  const double r2 = centre.squaredNorm() - x[2];
  if (!std::isfinite(r2) || r2 <= 1.0) return fit;
  const double radius = std::sqrt(r2);
  // The geometric residuals and the centre's covariance from their
  // Jacobian (d distance / d centre, d / d radius).
  Eigen::MatrixXd j(n, 3);
  double ss = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d d = points[i] - mean - centre;
    const double dist = d.norm();
    if (dist <= 0.0) return fit;
    ss += (dist - radius) * (dist - radius);
    j.row(i) << -d.x() / dist, -d.y() / dist, -1.0;
  }
  const double rms = std::sqrt(ss / std::max(1, n - 3));
  if (rms > kMaxOutlineResidualPx) return fit;
  const double sigma_r = std::max(kQuantisationPx, rms);
  const Eigen::Matrix3d info = j.transpose() * j;
  const Eigen::Matrix3d cov = sigma_r * sigma_r * info.inverse();
  if (!cov.allFinite() || cov(0, 0) < 0.0 || cov(1, 1) < 0.0) return fit;
  fit.centre_px = centre + mean;
  fit.radius_px = radius;
  fit.sigma_px = Eigen::Vector2d(std::sqrt(cov(0, 0)), std::sqrt(cov(1, 1)));
  // A circle whose centre lies beyond its own radius from every outline
  // point's mean is not this blob's disc (a sliver, a merged structure).
  fit.ok = fit.sigma_px.allFinite() && (fit.centre_px - mean).norm() < radius;
  return fit;
}

}  // namespace dockbench::lights::internal

#include "dockbench/render/target.h"

#include <cmath>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "dockbench/pose/synthetic.h"

namespace dockbench::render {

struct TargetRenderer::Impl {
  int width = 0, height = 0;
  TargetRenderOptions options;
  // Per sample: ray origin and direction (camera frame), or invalid.
  std::vector<Eigen::Vector3d> origin, direction;
  std::vector<char> valid;
  cv::Mat texture;  // 8-bit, the printed pattern
  Eigen::Vector2d texture_min_mm;
  double texels_per_mm = 1.0;
  Eigen::Vector2d paper_min_mm, paper_max_mm;

  // Gray level of the target at a target-plane point (mm), bilinear.
  double Sample(double x_mm, double y_mm) const {
    if (x_mm < paper_min_mm.x() || y_mm < paper_min_mm.y() || x_mm > paper_max_mm.x() ||
        y_mm > paper_max_mm.y())
      return options.background;
    // Texel i covers [i, i + 1) texel units; its centre is at i + 0.5.
    const double tx = (x_mm - texture_min_mm.x()) * texels_per_mm - 0.5;
    const double ty = (y_mm - texture_min_mm.y()) * texels_per_mm - 0.5;
    const int x0 = static_cast<int>(std::floor(tx)),
              y0 = static_cast<int>(std::floor(ty));
    const double fx = tx - x0, fy = ty - y0;
    auto at = [&](int x, int y) -> double {
      if (x < 0 || y < 0 || x >= texture.cols || y >= texture.rows)
        return 255.0;  // paper margin
      return texture.at<std::uint8_t>(y, x);
    };
    return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
           fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
  }
};

namespace {

// The printed pattern, about 4000 texels along its longer side.
void MakeTexture(const calib::CalibrationTarget& t, TargetRenderer::Impl* impl) {
  const Eigen::Vector2d lo = t.PatternMin(), hi = t.PatternMax();
  const Eigen::Vector2d size = hi - lo;
  impl->texels_per_mm = 4000.0 / std::max(size.x(), size.y());
  impl->texture_min_mm = lo;
  const int w = static_cast<int>(std::lround(size.x() * impl->texels_per_mm));
  const int h = static_cast<int>(std::lround(size.y() * impl->texels_per_mm));
  const double tpm = impl->texels_per_mm;
  auto texel = [&](double mm, double origin) {
    return static_cast<int>(std::lround((mm - origin) * tpm));
  };
  impl->texture = cv::Mat(h, w, CV_8U, cv::Scalar(255));
  // Squares (x, y) of side square_mm from x0, y0 up to x1, y1 (exclusive),
  // black where x + y is even: the chessboard's outer ring of squares starts
  // at -1, ChArUco's first square (OpenCV's layout) at 0.
  auto black_squares = [&](int x0, int y0, int x1, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x)
        if ((x + y) % 2 == 0)
          cv::rectangle(impl->texture,
                        cv::Rect(cv::Point(texel(x * t.square_mm, lo.x()),
                                           texel(y * t.square_mm, lo.y())),
                                 cv::Point(texel((x + 1) * t.square_mm, lo.x()),
                                           texel((y + 1) * t.square_mm, lo.y()))),
                        cv::Scalar(0), cv::FILLED);
  };
  if (t.type == calib::TargetType::kCharuco) {
    // Drawn here rather than with CharucoBoard::draw, which places squares at
    // truncated texel positions: squares exactly, markers from the board's
    // own marker corners.
    black_squares(0, 0, t.cols, t.rows);
    const auto dictionary =
        cv::aruco::getPredefinedDictionary(calib::ArucoDictionaryId(t.dictionary));
    const auto board =
        cv::aruco::CharucoBoard::create(t.cols, t.rows, static_cast<float>(t.square_mm),
                                        static_cast<float>(t.marker_mm), dictionary);
    const int side = static_cast<int>(std::lround(t.marker_mm * tpm));
    for (std::size_t m = 0; m < board->ids.size(); ++m) {
      cv::Mat marker;
      cv::aruco::drawMarker(dictionary, board->ids[m], side, marker, 1);
      const cv::Point corner(texel(board->objPoints[m][0].x, lo.x()),
                             texel(board->objPoints[m][0].y, lo.y()));
      const cv::Rect where(corner, cv::Size(side, side));
      if ((where & cv::Rect(0, 0, w, h)) == where) marker.copyTo(impl->texture(where));
    }
  } else if (t.type == calib::TargetType::kChessboard) {
    black_squares(-1, -1, t.cols, t.rows);
  } else {
    const int shift = 4;  // sub-texel circle centres
    for (const auto& p : t.ObjectPoints()) {
      const cv::Point c(
          static_cast<int>(std::lround((p.x() - lo.x()) * tpm * (1 << shift))),
          static_cast<int>(std::lround((p.y() - lo.y()) * tpm * (1 << shift))));
      cv::circle(impl->texture, c,
                 static_cast<int>(std::lround(0.25 * t.square_mm * tpm * (1 << shift))),
                 cv::Scalar(0), cv::FILLED, cv::LINE_AA, shift);
    }
  }
  const double margin = impl->options.paper_margin_squares * t.square_mm;
  impl->paper_min_mm = lo - Eigen::Vector2d(margin, margin);
  impl->paper_max_mm = hi + Eigen::Vector2d(margin, margin);
}

}  // namespace

PixelRayFunction CentralCameraRays(const CameraModel& camera) {
  return [camera](const Eigen::Vector2d& pixel, Eigen::Vector3d* origin,
                  Eigen::Vector3d* direction) {
    const UndistortResult r = Unproject(camera, pixel, 1e-6, 50);
    if (!r.ok) return false;
    *origin = Eigen::Vector3d::Zero();
    *direction = Eigen::Vector3d(r.normalized.x(), r.normalized.y(), 1.0).normalized();
    return true;
  };
}

TargetRenderer::TargetRenderer(const PixelRayFunction& rays, int width, int height,
                               const calib::CalibrationTarget& target,
                               const TargetRenderOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->width = width;
  impl_->height = height;
  impl_->options = options;
  impl_->options.supersample = std::max(1, options.supersample);
  const int ss = impl_->options.supersample;
  const std::size_t n = static_cast<std::size_t>(width) * height * ss * ss;
  impl_->origin.resize(n);
  impl_->direction.resize(n);
  impl_->valid.resize(n);
  std::size_t k = 0;
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
      for (int sy = 0; sy < ss; ++sy)
        for (int sx = 0; sx < ss; ++sx, ++k) {
          // Pixel (u, v) covers [u - 0.5, u + 0.5): OpenCV's pixel centres.
          const Eigen::Vector2d px(u - 0.5 + (sx + 0.5) / ss, v - 0.5 + (sy + 0.5) / ss);
          impl_->valid[k] = rays(px, &impl_->origin[k], &impl_->direction[k]) ? 1 : 0;
        }
  MakeTexture(target, impl_.get());
}

TargetRenderer::~TargetRenderer() = default;

cv::Mat TargetRenderer::Render(const Rigid3d& cam_from_target,
                               std::uint64_t view_seed) const {
  const Impl& m = *impl_;
  const int ss = m.options.supersample;
  const Eigen::Matrix3d Rt = cam_from_target.rotation.transpose();
  const Eigen::Vector3d t = cam_from_target.translation;
  cv::Mat image(m.height, m.width, CV_64F);
  std::size_t k = 0;
  for (int v = 0; v < m.height; ++v)
    for (int u = 0; u < m.width; ++u) {
      double sum = 0.0;
      for (int s = 0; s < ss * ss; ++s, ++k) {
        if (!m.valid[k]) {
          sum += 0.0;
          continue;
        }
        const Eigen::Vector3d o = Rt * (m.origin[k] - t), d = Rt * m.direction[k];
        const double lambda = -o.z() / d.z();
        if (!(lambda > 0.0) || !std::isfinite(lambda)) {
          sum += m.options.background;
          continue;
        }
        sum += m.Sample(o.x() + lambda * d.x(), o.y() + lambda * d.y());
      }
      image.at<double>(v, u) = sum / (ss * ss);
    }
  if (m.options.blur_sigma_px > 0.0)
    cv::GaussianBlur(image, image, cv::Size(0, 0), m.options.blur_sigma_px);
  if (m.options.noise_sigma > 0.0) {
    std::mt19937_64 rng(DeriveSeed(m.options.seed, view_seed));
    std::normal_distribution<double> noise(0.0, m.options.noise_sigma);
    for (int v = 0; v < m.height; ++v)
      for (int u = 0; u < m.width; ++u) image.at<double>(v, u) += noise(rng);
  }
  cv::Mat out;
  image.convertTo(out, CV_8U);  // rounds and saturates
  return out;
}

}  // namespace dockbench::render

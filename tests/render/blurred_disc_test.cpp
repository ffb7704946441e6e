// The renderer's disc through the PSF (render/src/blurred_disc.h): its
// profile is the convolution's, its flux the disc's, and its pixels carry
// no trace of where it falls on the grid.

#include "blurred_disc.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace dockbench::render::internal {
namespace {

// The convolution by brute force, in polar coordinates over the disc
// (512 x 512 midpoints, no outline to discretise), and at the centre in
// closed form.
double BruteForce(double radius, double sigma, double rho) {
  const int n = 512;
  const double dt = radius / n, da = 2.0 * M_PI / n;
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) {
      const double t = (i + 0.5) * dt, a = (k + 0.5) * da;
      const double dx = t * std::cos(a) - rho, dy = t * std::sin(a);
      sum += t * std::exp(-0.5 * (dx * dx + dy * dy) / (sigma * sigma));
    }
  return sum * dt * da / (2.0 * M_PI * sigma * sigma);
}

TEST(BlurredDisc, ItsProfileIsTheDiscsConvolutionWithThePsf) {
  for (const double radius : {0.3, 1.5, 6.0}) {
    const BlurredDisc disc(radius, 0.6);
    for (const double rho : {0.0, 0.5 * radius, radius, radius + 0.6, radius + 2.0})
      EXPECT_NEAR(disc.At(rho), BruteForce(radius, 0.6, rho), 3e-5)
          << radius << " " << rho;
    EXPECT_NEAR(disc.At(0.0), 1.0 - std::exp(-0.5 * radius * radius / 0.36), 1e-7);
  }
  // Far wider than the PSF: 1 inside, 0 outside, a half at the edge.
  const BlurredDisc wide(400.0, 0.6);
  EXPECT_DOUBLE_EQ(wide.At(10.0), 1.0);
  EXPECT_NEAR(wide.At(400.0), 0.5, 2e-3);  // the edge's curvature: 0.5 + s / (8 r) ...
  EXPECT_DOUBLE_EQ(wide.At(406.0), 0.0);
}

// A Gaussian-windowed centroid (the detector's, lights/src/gaussian_window.h)
// of a layer's first plane, settled from start.
double WindowedU(const cv::Mat& layer, const Eigen::Vector2d& start, double window) {
  Eigen::Vector2d c = start;
  for (int it = 0; it < 50; ++it) {
    double w_sum = 0.0, wu = 0.0, wv = 0.0;
    for (int r = 0; r < layer.rows; ++r)
      for (int col = 0; col < layer.cols; ++col) {
        const double du = col - c.x(), dv = r - c.y();
        const double w = std::exp(-0.5 * (du * du + dv * dv) / (window * window)) *
                         layer.at<cv::Vec3f>(r, col)[0];
        w_sum += w;
        wu += w * du;
        wv += w * dv;
      }
    c += 2.0 * Eigen::Vector2d(wu, wv) / w_sum;
  }
  return c.x();
}

// A light at 1.5 px radius (the pool camera's 50 mm LED at 10 m), moved
// across a pixel in 16 steps: its pixels' flux stays the disc's and its
// centroid and windowed centroid follow it. The disc sampled first (16 x 16
// points a pixel) and then blurred by a filter over its pixels, as the
// renderer drew it before 2026-12-25, keeps its edge's aliasing: a windowed
// centroid that moves with the grid. Measured: 0.00025 px RMS against
// 0.0032.
TEST(BlurredDisc, ItsCentreDoesNotLockToThePixelGrid) {
  const double radius = 1.5, sigma = 0.6, window = 1.2;
  const BlurredDisc disc(radius, sigma);
  double worst_flux = 0.0, sum2_plain = 0.0, sum2_windowed = 0.0, sum2_filtered = 0.0;
  for (int step = 0; step < 16; ++step) {
    const Eigen::Vector2d centre(15.0 + step / 16.0, 15.3);
    cv::Mat layer(31, 31, CV_32FC3, cv::Scalar::all(0));
    AddBlurredDisc(centre, disc, Eigen::Vector3d(1.0, 1.0, 1.0), 4, &layer);
    cv::Mat sampled(layer.size(), CV_32FC3, cv::Scalar::all(0));
    double flux = 0.0, u = 0.0;
    for (int r = 0; r < layer.rows; ++r)
      for (int c = 0; c < layer.cols; ++c) {
        const double v = layer.at<cv::Vec3f>(r, c)[0];
        flux += v;
        u += v * c;
        int inside = 0;
        for (int i = 0; i < 16; ++i)
          for (int j = 0; j < 16; ++j)
            inside += std::hypot(c - 0.5 + (j + 0.5) / 16 - centre.x(),
                                 r - 0.5 + (i + 0.5) / 16 - centre.y()) <= radius;
        sampled.at<cv::Vec3f>(r, c) = cv::Vec3f::all(inside / 256.0f);
      }
    cv::GaussianBlur(sampled, sampled, cv::Size(0, 0), sigma);
    worst_flux = std::max(worst_flux, std::abs(flux / (M_PI * radius * radius) - 1.0));
    sum2_plain += std::pow(u / flux - centre.x(), 2);
    sum2_windowed += std::pow(WindowedU(layer, centre, window) - centre.x(), 2);
    sum2_filtered += std::pow(WindowedU(sampled, centre, window) - centre.x(), 2);
  }
  const double plain = std::sqrt(sum2_plain / 16),
               windowed = std::sqrt(sum2_windowed / 16),
               filtered = std::sqrt(sum2_filtered / 16);
  std::printf(
      "flux within %.1e, centroid bias RMS %.5f px, windowed %.5f px (sampled, then "
      "filtered: %.5f px)\n",
      worst_flux, plain, windowed, filtered);
  EXPECT_LT(worst_flux, 1e-3);
  EXPECT_LT(plain, 1e-4);
  EXPECT_LT(windowed, 1e-3);
  EXPECT_GT(filtered, 5.0 * windowed);
}

}  // namespace
}  // namespace dockbench::render::internal

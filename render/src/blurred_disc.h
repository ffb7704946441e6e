// A uniformly bright disc seen through a Gaussian PSF, integrated over each
// pixel: the optics blur the image before the sensor's pixels sample it.
// Blurring the sampled disc instead (a filter over the pixels) keeps the
// aliasing of its sharp edge: a windowed centroid of it moves with the
// light's place on the pixel grid by 0.004-0.007 px RMS for discs of 1.3-2.2
// px radius and a 0.6 px PSF, 0.0001-0.0005 px for this image (a 2-D
// simulation at 32 x 32 samples a pixel; docs/lights.md, "The renderer's
// blur").
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

namespace dockbench::render::internal {

// The blurred disc's radial profile: its value (1 inside a wide disc, 0 far
// outside) at a distance from its centre, from a table of the exact
// convolution at 1/16 of the PSF's sigma, linear between (2e-4 of the
// peak; a table's error is the same all round, and moves no centre).
class BlurredDisc {
 public:
  BlurredDisc(double radius_px, double psf_sigma_px);
  double At(double distance_px) const;
  // Within inner_px it is 1, beyond outer_px 0, to 1e-12.
  double inner_px() const { return inner_; }
  double outer_px() const { return outer_; }

 private:
  double inner_ = 0.0, outer_ = 0.0, step_ = 1.0;
  std::vector<double> table_;  // from inner_ in steps of step_
};

// Adds surface_bgr times each pixel's integral of the disc centred at
// centre (OpenCV's pixel convention) to a CV_32FC3 layer; a pixel the
// profile varies over is integrated on supersample x supersample points.
void AddBlurredDisc(const Eigen::Vector2d& centre, const BlurredDisc& disc,
                    const Eigen::Vector3d& surface_bgr, int supersample, cv::Mat* layer);

}  // namespace dockbench::render::internal

// The image deformations of the paper's robustness study, applied to an
// image in floating point (values 0..1, gray or BGR):
// Gaussian blur (sigma 1-10 px), HSV scaling (saturation and value times
// 0.5-1), gamma (0.2-3.5) and a non-uniform illumination field.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace dockbench::render {

struct ImageDeformation {
  double blur_sigma_px = 0.0;  // 0: none
  double hsv_scale = 1.0;      // multiplies S and V; 1: none
  double gamma = 1.0;          // out = in^gamma; 1: none
  // Illumination multiplied by 1 - strength * (distance from a bright spot
  // at (0.3 W, 0.3 H) / image diagonal); 0: none.
  double illumination_strength = 0.0;

  bool Validate(std::string* error) const;
  bool IsIdentity() const;
};

// In place on a CV_32FC1 or CV_32FC3 image with values in [0, 1].
void ApplyDeformation(const ImageDeformation& deformation, cv::Mat* image_f32);

}  // namespace dockbench::render

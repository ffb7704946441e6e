#include "dockbench/render/deform.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace dockbench::render {

bool ImageDeformation::Validate(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(blur_sigma_px >= 0.0 && blur_sigma_px <= 50.0))
    return fail("blur_sigma_px: must be in [0, 50]");
  if (!(hsv_scale > 0.0 && hsv_scale <= 1.0)) return fail("hsv_scale: must be in (0, 1]");
  if (!(gamma > 0.0 && gamma <= 10.0)) return fail("gamma: must be in (0, 10]");
  if (!(illumination_strength >= 0.0 && illumination_strength < 1.0))
    return fail("illumination_strength: must be in [0, 1)");
  return true;
}

bool ImageDeformation::IsIdentity() const {
  return blur_sigma_px == 0.0 && hsv_scale == 1.0 && gamma == 1.0 &&
         illumination_strength == 0.0;
}

void ApplyDeformation(const ImageDeformation& d, cv::Mat* image) {
  if (d.illumination_strength > 0.0) {
    cv::Mat field(image->rows, image->cols, CV_32F);
    const double cx = 0.3 * image->cols, cy = 0.3 * image->rows;
    const double diag = std::hypot(image->cols, image->rows);
    for (int r = 0; r < image->rows; ++r) {
      float* row = field.ptr<float>(r);
      for (int c = 0; c < image->cols; ++c)
        row[c] = static_cast<float>(1.0 - d.illumination_strength *
                                              std::hypot(c - cx, r - cy) / diag);
    }
    if (image->channels() == 3) cv::cvtColor(field, field, cv::COLOR_GRAY2BGR);
    cv::multiply(*image, field, *image);
  }
  if (d.hsv_scale != 1.0) {
    if (image->channels() == 3) {
      cv::Mat hsv;
      cv::cvtColor(*image, hsv, cv::COLOR_BGR2HSV);
      hsv = hsv.mul(cv::Scalar(1.0, d.hsv_scale, d.hsv_scale));
      cv::cvtColor(hsv, *image, cv::COLOR_HSV2BGR);
    } else {
      *image *= d.hsv_scale;  // V of a gray image is the image
    }
  }
  if (d.gamma != 1.0) {
    cv::max(*image, 0.0, *image);
    cv::pow(*image, d.gamma, *image);
  }
  if (d.blur_sigma_px > 0.0)
    cv::GaussianBlur(*image, *image, cv::Size(0, 0), d.blur_sigma_px);
}

}  // namespace dockbench::render

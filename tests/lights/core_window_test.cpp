// The core centre's window (lights/src/core_centre.h) on a core that fills
// its whole crop: no pixel lies outside it for the inscribed radius to be
// measured to.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "core_centre.h"

namespace dockbench::lights::internal {
namespace {

// A frame of a few pixels, all of it the light: the distance transform's
// infinity once sized the flanks' window at petabytes (fuzz_detector). Its
// centre is the crop's.
TEST(CoreCentre, ACoreFillingItsWholeCropIsCentredInIt) {
  for (const cv::Size size : {cv::Size(1, 2), cv::Size(3, 3), cv::Size(5, 2)}) {
    cv::Mat channel(size, CV_8U, cv::Scalar(250)), labels(size, CV_32S, cv::Scalar(1));
    const Eigen::Vector2d middle(0.5 * (size.width - 1), 0.5 * (size.height - 1));
    const CoreCentreResult r = CoreCentre(
        channel, labels, 1, cv::Rect(cv::Point(0, 0), size), middle, 20.0, 80.0);
    EXPECT_TRUE(r.centre_px.allFinite()) << size;
    EXPECT_LT((r.centre_px - middle).norm(), 0.5) << size;
  }
}

}  // namespace
}  // namespace dockbench::lights::internal

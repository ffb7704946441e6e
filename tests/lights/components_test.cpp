// LabelComponents is cv::connectedComponentsWithStats's labelling and
// statistics, bit for bit for every component: masks of every density
// (isolated pixels to one component filling the mask), discs and rings,
// components on the mask's edges, a region of interest of a larger mask.
#include "components.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

namespace dockbench::lights::internal {
namespace {

void ExpectAsOpenCv(const cv::Mat& mask, const char* what) {
  cv::Mat labels, stats, centroids, cv_labels, cv_stats, cv_centroids;
  const int n = LabelComponents(mask, &labels, &stats, &centroids);
  const int cv_n = cv::connectedComponentsWithStats(mask, cv_labels, cv_stats,
                                                    cv_centroids, 8, CV_32S);
  ASSERT_EQ(n, cv_n) << what;
  EXPECT_EQ(cv::countNonZero(labels != cv_labels), 0) << what;
  EXPECT_EQ(stats.at<int>(0, cv::CC_STAT_AREA), cv_stats.at<int>(0, cv::CC_STAT_AREA))
      << what;
  for (int k = 1; k < n; ++k) {
    for (int s = 0; s < cv::CC_STAT_MAX; ++s)
      EXPECT_EQ(stats.at<int>(k, s), cv_stats.at<int>(k, s)) << what << " label " << k;
    // Exact: both divide the same integer sums by the same area.
    EXPECT_EQ(centroids.at<double>(k, 0), cv_centroids.at<double>(k, 0)) << what;
    EXPECT_EQ(centroids.at<double>(k, 1), cv_centroids.at<double>(k, 1)) << what;
  }
}

TEST(LabelComponents, IsOpenCvsLabellingAndStatisticsOnRandomMasks) {
  std::mt19937 rng(5);
  for (const double density : {0.0, 0.02, 0.2, 0.5, 0.8, 1.0}) {
    cv::Mat noise(97, 131, CV_8U);
    cv::randu(noise, 0, 256);
    // Uniform noise thresholded: density of set pixels as asked.
    ExpectAsOpenCv(noise < 256.0 * density, "noise");
  }
  cv::Mat shapes(240, 320, CV_8U, cv::Scalar(0));
  std::uniform_int_distribution<int> x(-10, 330), y(-10, 250), radius(1, 30);
  for (int i = 0; i < 40; ++i) {
    const cv::Point centre(x(rng), y(rng));
    const int r = radius(rng);
    cv::circle(shapes, centre, r, cv::Scalar(255), i % 3 == 0 ? 2 : cv::FILLED);
  }
  ExpectAsOpenCv(shapes, "discs and rings");
  ExpectAsOpenCv(shapes(cv::Rect(17, 23, 200, 150)), "region of a mask");
  ExpectAsOpenCv(cv::Mat(1, 50, CV_8U, cv::Scalar(255)), "one row");
}

}  // namespace
}  // namespace dockbench::lights::internal

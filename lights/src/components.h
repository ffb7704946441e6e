// 8-connected components of a binary mask with their statistics, as
// cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8,
// CV_32S) gives them, bit for bit for every component
// (tests/lights/components_test.cpp); of the background (label 0) only its
// area.
// OpenCV's version took four times its plain labelling's time on the pool
// footage's frames (1.2 ms against 0.27 on a 720 x 576 mask): its
// statistics cost more than the labelling, one pass here.
#pragma once

#include <opencv2/core.hpp>

namespace dockbench::lights::internal {

// Returns the number of labels, the background's (0) included; stats is
// n x 5 CV_32S (cv::CC_STAT_*), centroids n x 2 CV_64F.
int LabelComponents(const cv::Mat& mask, cv::Mat* labels, cv::Mat* stats,
                    cv::Mat* centroids);

}  // namespace dockbench::lights::internal

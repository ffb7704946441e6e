#include "components.h"

#include <algorithm>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace dockbench::lights::internal {

int LabelComponents(const cv::Mat& mask, cv::Mat* labels, cv::Mat* stats,
                    cv::Mat* centroids) {
  const int n = cv::connectedComponents(mask, *labels, 8, CV_32S);
  struct Extent {
    int c0, r0, c1, r1, area = 0;
    std::uint64_t sum_c = 0, sum_r = 0;
  };
  std::vector<Extent> extent(n, Extent{mask.cols, mask.rows, -1, -1});
  // By runs of one label along a row: a light's pixels are a few dozen
  // runs, not thousands of pixels.
  for (int r = 0; r < labels->rows; ++r) {
    const int* label = labels->ptr<int>(r);
    for (int c = 0; c < labels->cols;) {
      const int k = label[c];
      const int first = c;
      while (c < labels->cols && label[c] == k) ++c;
      if (!k) continue;
      const int last = c - 1, length = c - first;
      Extent& e = extent[k];
      e.c0 = std::min(e.c0, first), e.c1 = std::max(e.c1, last);
      e.r0 = std::min(e.r0, r), e.r1 = std::max(e.r1, r);
      e.area += length;
      e.sum_c += static_cast<std::uint64_t>(first + last) * length / 2;
      e.sum_r += static_cast<std::uint64_t>(r) * length;
    }
  }
  stats->create(n, cv::CC_STAT_MAX, CV_32S);
  centroids->create(n, 2, CV_64F);
  int foreground = 0;
  for (int k = 1; k < n; ++k) {
    const Extent& e = extent[k];
    int* s = stats->ptr<int>(k);
    s[cv::CC_STAT_LEFT] = e.c0, s[cv::CC_STAT_TOP] = e.r0;
    s[cv::CC_STAT_WIDTH] = e.c1 - e.c0 + 1, s[cv::CC_STAT_HEIGHT] = e.r1 - e.r0 + 1;
    s[cv::CC_STAT_AREA] = e.area;
    foreground += e.area;
    double* centroid = centroids->ptr<double>(k);
    centroid[0] = static_cast<double>(e.sum_c) / e.area;
    centroid[1] = static_cast<double>(e.sum_r) / e.area;
  }
  // The background's area only: its box and centroid (every unset pixel's)
  // are nobody's question, and a pass of their own.
  int* background = stats->ptr<int>(0);
  background[cv::CC_STAT_LEFT] = background[cv::CC_STAT_TOP] = 0;
  background[cv::CC_STAT_WIDTH] = mask.cols, background[cv::CC_STAT_HEIGHT] = mask.rows;
  background[cv::CC_STAT_AREA] = static_cast<int>(mask.total()) - foreground;
  centroids->at<double>(0, 0) = centroids->at<double>(0, 1) = 0.0;
  return n;
}

}  // namespace dockbench::lights::internal

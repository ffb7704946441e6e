// Row tests on 8-bit masks (private to the detector and the threshold).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

namespace dockbench::lights::internal {

// Whether row r of an 8-bit mask has a nonzero pixel. cv::countNonZero on a
// row costs several hundred instructions of call overhead, more than the
// OR of a 720-pixel row, and the detector asks it of every row of a frame.
inline bool RowHasNonZero(const cv::Mat& mask, int r) {
  const std::uint8_t* p = mask.ptr<std::uint8_t>(r);
  std::uint8_t any = 0;
  for (int c = 0; c < mask.cols; ++c) any |= p[c];
  return any != 0;
}

}  // namespace dockbench::lights::internal

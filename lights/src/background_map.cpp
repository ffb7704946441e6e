#include "background_map.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "mask_rows.h"
#include "median.h"

namespace dockbench::lights::internal {
namespace {

// A tile with fewer unmasked pixels than this share is a light's, not the
// water's.
constexpr double kMinWaterShare = 0.25;

double IntegralAt(const cv::Mat& integral, int r, int c) {
  return integral.depth() == CV_32S ? integral.at<std::int32_t>(r, c)
                                    : integral.at<double>(r, c);
}

template <typename Pixel>
void AddMasked(const cv::Mat& channel, const cv::Mat& foreground,
               const std::vector<int>& tile_of_col, const std::vector<int>& tile_of_row,
               cv::Mat* masked_sum, cv::Mat* masked_count) {
  for (int r = 0; r < channel.rows; ++r) {
    if (!RowHasNonZero(foreground, r)) continue;
    const Pixel* value = channel.ptr<Pixel>(r);
    const std::uint8_t* masked = foreground.ptr<std::uint8_t>(r);
    double* sum = masked_sum->ptr<double>(tile_of_row[r]);
    int* count = masked_count->ptr<int>(tile_of_row[r]);
    for (int c = 0; c < channel.cols; ++c) {
      if (!masked[c]) continue;
      sum[tile_of_col[c]] += value[c];
      ++count[tile_of_col[c]];
    }
  }
}

// Tiles without a level take their measured neighbours' median, ring by
// ring; false when no tile was measured.
bool FillFromNeighbours(cv::Mat* levels) {
  cv::Mat& m = *levels;
  for (int pass = 0; pass < m.rows + m.cols; ++pass) {
    cv::Mat next = m.clone();
    bool missing = false;
    std::vector<float> around;
    for (int r = 0; r < m.rows; ++r)
      for (int c = 0; c < m.cols; ++c) {
        if (!std::isnan(m.at<float>(r, c))) continue;
        around.clear();
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) {
            const int rr = r + dr, cc = c + dc;
            if (rr < 0 || cc < 0 || rr >= m.rows || cc >= m.cols) continue;
            if (!std::isnan(m.at<float>(rr, cc))) around.push_back(m.at<float>(rr, cc));
          }
        if (around.empty()) {
          missing = true;
          continue;
        }
        next.at<float>(r, c) = static_cast<float>(UpperMedian(&around));
      }
    m = next;
    if (!missing) return true;
  }
  return false;
}

// A light's halo that lifts a tile it does not fill: the tile is an outlier
// among its neighbours, which a plane's slope is not. A tile further than
// outlier from the 3 x 3 median over the tiles takes that median
// (SExtractor's BACK_FILTERTHRESH): the median of a curved water is not its
// middle tile's level (0.9 counts off on the test's water where every tile
// took it). The grid is first extended by a tile on each side along its
// slope, so that the median of a plane is the plane up to its corners
// (repeated edge tiles shift a corner tile by the lesser of its two slopes:
// 3 counts on the test's water).
cv::Mat FilterOutliers(const cv::Mat& levels, double outlier) {
  if (levels.rows < 2 || levels.cols < 2) return levels;
  const int ny = levels.rows, nx = levels.cols;
  cv::Mat grown(ny + 2, nx + 2, CV_32F);
  levels.copyTo(grown(cv::Rect(1, 1, nx, ny)));
  for (int r = 1; r <= ny; ++r) {
    grown.at<float>(r, 0) = 2 * grown.at<float>(r, 1) - grown.at<float>(r, 2);
    grown.at<float>(r, nx + 1) = 2 * grown.at<float>(r, nx) - grown.at<float>(r, nx - 1);
  }
  for (int c = 0; c <= nx + 1; ++c) {
    grown.at<float>(0, c) = 2 * grown.at<float>(1, c) - grown.at<float>(2, c);
    grown.at<float>(ny + 1, c) = 2 * grown.at<float>(ny, c) - grown.at<float>(ny - 1, c);
  }
  cv::Mat median;
  cv::medianBlur(grown, median, 3);
  cv::Mat filtered = levels.clone();
  for (int r = 0; r < ny; ++r)
    for (int c = 0; c < nx; ++c) {
      const float m = median.at<float>(r + 1, c + 1);
      if (std::abs(filtered.at<float>(r, c) - m) > outlier) filtered.at<float>(r, c) = m;
    }
  return filtered;
}

}  // namespace

BackgroundMap::BackgroundMap(const cv::Mat& channel, const cv::Mat& integral,
                             const cv::Mat& foreground, double pixel_noise) {
  const int nx =
      std::max(1, static_cast<int>(std::lround(channel.cols / double(kTilePx))));
  const int ny =
      std::max(1, static_cast<int>(std::lround(channel.rows / double(kTilePx))));
  tile_w_ = channel.cols / static_cast<double>(nx);
  tile_h_ = channel.rows / static_cast<double>(ny);
  auto edge = [](int i, double tile) { return static_cast<int>(std::lround(i * tile)); };
  std::vector<int> tile_of_col(channel.cols), tile_of_row(channel.rows);
  for (int t = 0; t < nx; ++t)
    for (int c = edge(t, tile_w_); c < edge(t + 1, tile_w_); ++c) tile_of_col[c] = t;
  for (int t = 0; t < ny; ++t)
    for (int r = edge(t, tile_h_); r < edge(t + 1, tile_h_); ++r) tile_of_row[r] = t;
  // The frame's sums come from the threshold's integral image; only the few
  // rows that hold a light are read pixel by pixel, for what they mask.
  cv::Mat masked_sum(ny, nx, CV_64F, cv::Scalar(0)),
      masked_count(ny, nx, CV_32S, cv::Scalar(0));
  if (channel.depth() == CV_8U)
    AddMasked<std::uint8_t>(channel, foreground, tile_of_col, tile_of_row, &masked_sum,
                            &masked_count);
  else
    AddMasked<std::uint16_t>(channel, foreground, tile_of_col, tile_of_row, &masked_sum,
                             &masked_count);
  cv::Mat levels(ny, nx, CV_32F);
  for (int ty = 0; ty < ny; ++ty)
    for (int tx = 0; tx < nx; ++tx) {
      const int x0 = edge(tx, tile_w_), x1 = edge(tx + 1, tile_w_);
      const int y0 = edge(ty, tile_h_), y1 = edge(ty + 1, tile_h_);
      const double sum = IntegralAt(integral, y1, x1) - IntegralAt(integral, y0, x1) -
                         IntegralAt(integral, y1, x0) + IntegralAt(integral, y0, x0);
      const int area = (x1 - x0) * (y1 - y0);
      const int water = area - masked_count.at<int>(ty, tx);
      levels.at<float>(ty, tx) =
          water >= 4 && water >= kMinWaterShare * area
              ? static_cast<float>((sum - masked_sum.at<double>(ty, tx)) / water)
              : std::numeric_limits<float>::quiet_NaN();
    }
  if (!FillFromNeighbours(&levels)) return;
  levels_ = FilterOutliers(levels, pixel_noise);
}

double BackgroundMap::At(double u, double v) const {
  // Tile centres at (i + 0.5) tile widths; beyond the outer ones the outer
  // two tiles' slope goes on to the frame's edge: the water does not level
  // off there, and a map held level would leave a light by the edge leaning
  // as a level window does.
  auto axis = [](double p, double tile, int n, int* i0, double* f) {
    const double x = std::clamp(p / tile - 0.5, -0.5, n - 0.5);
    *i0 = std::clamp(static_cast<int>(std::floor(x)), 0, std::max(0, n - 2));
    *f = n > 1 ? x - *i0 : 0.0;
  };
  int x0 = 0, y0 = 0;
  double fx = 0.0, fy = 0.0;
  axis(u, tile_w_, levels_.cols, &x0, &fx);
  axis(v, tile_h_, levels_.rows, &y0, &fy);
  const int x1 = std::min(x0 + 1, levels_.cols - 1),
            y1 = std::min(y0 + 1, levels_.rows - 1);
  const double top =
      (1 - fx) * levels_.at<float>(y0, x0) + fx * levels_.at<float>(y0, x1);
  const double bottom =
      (1 - fx) * levels_.at<float>(y1, x0) + fx * levels_.at<float>(y1, x1);
  return (1 - fy) * top + fy * bottom;
}

}  // namespace dockbench::lights::internal

// libdockbench_video.so: cv::VideoCapture behind VideoReader.
#include "video_plugin.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <opencv2/videoio.hpp>

namespace dockbench {
namespace {

class CaptureReader : public VideoReader {
 public:
  CaptureReader(cv::VideoCapture capture, int stride, int total)
      : capture_(std::move(capture)), stride_(stride), total_(total) {}
  int total() const override { return total_; }
  int width_px() const override {
    return static_cast<int>(std::min(capture_.get(cv::CAP_PROP_FRAME_WIDTH), 1e9));
  }
  int height_px() const override {
    return static_cast<int>(std::min(capture_.get(cv::CAP_PROP_FRAME_HEIGHT), 1e9));
  }
  double fps() const override {
    const double f = capture_.get(cv::CAP_PROP_FPS);
    return std::isfinite(f) && f > 0.0 && f <= 1e6 ? f : 0.0;
  }
  bool Next(cv::Mat* image) override {
    for (int skip = 0; skip < (first_ ? 0 : stride_ - 1); ++skip)
      if (!capture_.grab()) return false;
    first_ = false;
    if (!capture_.read(*image) || image->empty()) return false;
    const double ms = capture_.get(cv::CAP_PROP_POS_MSEC);
    time_s_ = std::isfinite(ms) && ms >= 0.0 && ms <= 1e12 ? ms / 1000.0 : std::nan("");
    return true;
  }
  double time_s() const override { return time_s_; }

 private:
  cv::VideoCapture capture_;
  int stride_ = 1, total_ = -1;
  bool first_ = true;
  double time_s_ = std::nan("");
};

}  // namespace

// Which build's interface this plugin has (io/plugin.h).
extern "C" __attribute__((visibility("default"))) const char* DockbenchPluginAbi() {
  return DOCKBENCH_PLUGIN_ABI;
}

extern "C" VideoReader* DockbenchOpenVideo(const std::string& path, int stride,
                                           std::string* error) {
  // FFmpeg logs its own complaints to stderr, and other back-ends
  // (GStreamer) print several lines: dockbench's one line says what went
  // wrong. FFmpeg alone reads files; the others are not tried.
  ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);
  cv::VideoCapture capture;
  capture.open(path, cv::CAP_FFMPEG);
  if (!capture.isOpened()) {
    *error = path + ": cannot open as a video";
    return nullptr;
  }
  const double n = capture.get(cv::CAP_PROP_FRAME_COUNT);
  const int total = n > 0 ? static_cast<int>((n + stride - 1) / stride) : -1;
  return new CaptureReader(std::move(capture), stride, total);
}

}  // namespace dockbench

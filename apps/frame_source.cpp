#include "frame_source.h"

#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "commands.h"
#include "dockbench/calib/detect.h"

namespace dockbench {

FrameSource::FrameSource(const std::string& image_path, const std::string& images_path,
                         const std::string& video_path, int frame_stride)
    : stride_(frame_stride) {
  if (!video_path.empty()) {
    if (!std::filesystem::exists(video_path)) throw InputError(video_path + ": no such file");
    // FFmpeg logs its own complaints to stderr; dockbench's one-line
    // error says what went wrong.
    ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);
    video_.open(video_path);
    if (!video_.isOpened()) throw InputError(video_path + ": cannot open as a video");
    name_ = std::filesystem::path(video_path).filename().string();
    const double n = video_.get(cv::CAP_PROP_FRAME_COUNT);
    total_ = n > 0 ? static_cast<int>((n + stride_ - 1) / stride_) : -1;
  } else if (!image_path.empty()) {
    files_.push_back(image_path);
    total_ = 1;
  } else {
    files_ = ListImages(images_path);
    if (files_.empty()) throw InputError(images_path + ": no images (png, jpg, bmp, tif, pgm/ppm)");
    total_ = static_cast<int>(files_.size());
  }
}

bool FrameSource::Next(std::string* id, cv::Mat* image, std::string* error) {
  error->clear();
  if (video_.isOpened()) {
    for (int skip = 0; skip < (index_ == 0 ? 0 : stride_ - 1); ++skip)
      if (!video_.grab()) return false;
    if (!video_.read(*image) || image->empty()) return false;
    *id = name_ + ":" + std::to_string(index_ * stride_);
    ++index_;
    return true;
  }
  if (index_ >= static_cast<int>(files_.size())) return false;
  const std::string& path = files_[index_++];
  *id = std::filesystem::path(path).filename().string();
  *image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image->empty()) *error = path + ": cannot read as an image";
  return true;
}

}  // namespace dockbench

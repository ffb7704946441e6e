#include "frame_source.h"

#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "commands.h"
#include "dockbench/calib/detect.h"
#include "dockbench/io/image_io.h"

namespace dockbench {

FrameSource::FrameSource(const std::string& image_path, const std::string& images_path,
                         const std::string& video_path, int frame_stride)
    : stride_(frame_stride) {
  if (!video_path.empty()) {
    std::error_code ec;
    if (!std::filesystem::exists(video_path, ec))
      throw InputError(video_path + ": no such file");
    if (!std::filesystem::is_regular_file(video_path, ec))
      throw InputError(video_path + ": not a regular file (a folder, device or pipe)");
    // FFmpeg logs its own complaints to stderr, and other back-ends
    // (GStreamer) print several lines: dockbench's one line says what went
    // wrong. FFmpeg alone reads files; the others are not tried.
    ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);
    {
      io::QuietStderr quiet;
      video_.open(video_path, cv::CAP_FFMPEG);
    }
    if (!video_.isOpened()) throw InputError(video_path + ": cannot open as a video");
    const double w = video_.get(cv::CAP_PROP_FRAME_WIDTH),
                 h = video_.get(cv::CAP_PROP_FRAME_HEIGHT);
    if (w > 0 && h > 0) {  // 0: not known before a frame is read
      const std::string why = io::ImageSizeProblem(static_cast<int>(std::min(w, 1e9)),
                                                   static_cast<int>(std::min(h, 1e9)));
      if (!why.empty()) throw InputError(video_path + ": frames of " + why);
    }
    name_ = std::filesystem::path(video_path).filename().string();
    const double n = video_.get(cv::CAP_PROP_FRAME_COUNT);
    total_ = n > 0 ? static_cast<int>((n + stride_ - 1) / stride_) : -1;
  } else if (!image_path.empty()) {
    files_.push_back(image_path);
    total_ = 1;
  } else {
    files_ = io::ListImages(images_path);
    if (files_.empty())
      throw InputError(images_path + ": no images (png, jpg, bmp, tif, pgm/ppm)");
    total_ = static_cast<int>(files_.size());
  }
}

bool FrameSource::Next(std::string* id, cv::Mat* image, std::string* error) {
  error->clear();
  if (video_.isOpened()) {
    io::QuietStderr quiet;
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
  *image = io::ReadImageFile(path, cv::IMREAD_UNCHANGED, error);
  return true;
}

}  // namespace dockbench

#include "frame_source.h"

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>  // IMREAD_* only: decoding is the codecs plugin's

#include "commands.h"
#include "dockbench/calib/detect.h"
#include "dockbench/io/frame_times.h"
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
    std::string error;
    video_ = OpenVideo(video_path, frame_stride, &error);
    if (!video_) throw InputError(error);
    name_ = std::filesystem::path(video_path).filename().string();
    total_ = video_->total();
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
  io::PendingFrame frame;
  if (!NextPending(&frame)) return false;
  *id = std::move(frame.name);
  *image = frame.decode(error);
  return true;
}

bool FrameSource::NextPending(io::PendingFrame* frame) {
  if (video_) {
    io::QuietStderr quiet;  // FFmpeg's codec libraries' own messages
    cv::Mat image;
    if (!video_->Next(&image)) return false;
    const std::string id = name_ + ":" + std::to_string(index_ * stride_);
    ++index_;
    if (const double t = video_->time_s(); std::isfinite(t)) {
      std::lock_guard<std::mutex> lock(video_times_mutex_);
      video_times_[id] = t;
    }
    *frame = io::DecodedFrame(id, std::move(image), "");
    return true;
  }
  if (index_ >= static_cast<int>(files_.size())) return false;
  const std::string path = files_[index_++];
  frame->name = std::filesystem::path(path).filename().string();
  frame->decode = [path](std::string* error) {
    return io::ReadImageFile(path, cv::IMREAD_UNCHANGED, error);
  };
  return true;
}

void FrameSource::UseTimesFile(const std::string& path) {
  std::string error;
  auto times = io::ReadFrameTimesFile(path, &error);
  if (!times) throw InputError("--times: " + error);
  for (const auto& f : files_) {
    const std::string name = std::filesystem::path(f).filename().string();
    if (!times->count(name))
      throw InputError("--times: " + path + ": no time for frame '" + name + "'");
  }
  file_times_ = std::move(*times);
}

std::optional<double> FrameSource::TimeOf(const std::string& id) {
  if (!file_times_.empty()) {
    const auto it = file_times_.find(id);
    if (it != file_times_.end()) return it->second;
    return std::nullopt;
  }
  std::lock_guard<std::mutex> lock(video_times_mutex_);
  const auto it = video_times_.find(id);
  if (it == video_times_.end()) return std::nullopt;
  const double t = it->second;
  video_times_.erase(it);
  return t;
}

}  // namespace dockbench

// Frames of --image, --images or --video, one at a time (apps/ only).
#pragma once

#include <memory>
#include <mutex>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "dockbench/io/frame_reader.h"
#include "video_plugin.h"

namespace dockbench {

class FrameSource {
 public:
  // Exactly one of the three is non-empty. Throws InputError when nothing
  // can be read (no such video, no images in the folder).
  FrameSource(const std::string& image_path, const std::string& images_path,
              const std::string& video_path, int frame_stride);
  // Frames to come (-1 when the video does not say).
  int total() const { return total_; }
  bool is_video() const { return video_ != nullptr; }
  // A video's frames a second as the file states them; 0 otherwise.
  double fps() const { return video_ ? video_->fps() : 0.0; }
  // False at the end. An unreadable file gives an empty image and *error.
  bool Next(std::string* id, cv::Mat* image, std::string* error);
  // The same frames for io::DecodeAhead: a file's decode is left to the
  // frame (any thread may run it); a video's frame is decoded here, in order.
  bool NextPending(io::PendingFrame* frame);
  // Each image's time from a times file (io/frame_times.h), for image files
  // (the command refuses it with a video): every image the source will read
  // must be in it (InputError naming the first missing).
  void UseTimesFile(const std::string& path);
  // Whether frames carry times (a video's presentation times, a times file).
  bool has_times() const { return is_video() || !file_times_.empty(); }
  // The time of frame `id` as read (nullopt when it has none); a video's is
  // forgotten once asked for, so that memory stays flat. Safe to call while
  // another thread reads ahead.
  std::optional<double> TimeOf(const std::string& id);

 private:
  std::vector<std::string> files_;
  std::unique_ptr<VideoReader> video_;  // the plugin's (video_plugin.h)
  std::string name_;
  int stride_ = 1, index_ = 0, total_ = -1;
  std::unordered_map<std::string, double> file_times_;
  std::mutex video_times_mutex_;
  std::unordered_map<std::string, double> video_times_;  // read, not yet asked for
};

}  // namespace dockbench

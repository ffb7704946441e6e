#include "dockbench/io/image_io.h"
#include "dockbench/io/plugin.h"
#include "video_plugin.h"

namespace dockbench {
namespace {

using OpenFunction = VideoReader* (*)(const std::string&, int, std::string*);

}  // namespace

std::unique_ptr<VideoReader> OpenVideo(const std::string& path, int stride,
                                       std::string* error) {
  std::string why;
  const auto open = reinterpret_cast<OpenFunction>(
      io::PluginSymbol("libdockbench_video.so", "DockbenchOpenVideo", &why));
  if (!open) {
    *error = "--video: the video reader cannot be loaded (" + why + ")";
    return nullptr;
  }
  std::unique_ptr<VideoReader> video;
  {
    io::QuietStderr quiet;
    video.reset(open(path, stride, error));
  }
  if (!video) return nullptr;
  if (video->width_px() > 0 && video->height_px() > 0) {
    const std::string size = io::ImageSizeProblem(video->width_px(), video->height_px());
    if (!size.empty()) {
      *error = path + ": frames of " + size;
      return nullptr;
    }
  }
  return video;
}

}  // namespace dockbench

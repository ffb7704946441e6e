#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "dockbench/io/image_io.h"
#include "video_plugin.h"

namespace dockbench {
namespace {

constexpr const char* kPluginName = "libdockbench_video.so";

// Where the plugin may be: where DOCKBENCH_VIDEO_PLUGIN says (a program
// that runs the commands in-process: the tests), beside the executable (the
// build tree's dockbench), and the installed tree's library folder relative
// to the executable (a prefix can move).
std::vector<std::filesystem::path> PluginCandidates() {
  std::vector<std::filesystem::path> paths;
  if (const char* given = std::getenv("DOCKBENCH_VIDEO_PLUGIN"); given && *given)
    paths.emplace_back(given);
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    paths.push_back(exe.parent_path() / kPluginName);
    paths.push_back(exe.parent_path().parent_path() / DOCKBENCH_INSTALL_LIBDIR /
                    "dockbench" / kPluginName);
  }
  return paths;
}

using OpenFunction = VideoReader* (*)(const std::string&, int, std::string*);

// Loaded once; the plugin stays loaded for the process's life.
OpenFunction LoadPlugin(std::string* error) {
  static OpenFunction open = nullptr;
  static std::string why;
  static bool tried = false;
  if (!tried) {
    tried = true;
    for (const auto& path : PluginCandidates()) {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(path, ec)) continue;
      void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!handle) {
        why = path.string() + ": " + ::dlerror();
        continue;
      }
      open = reinterpret_cast<OpenFunction>(::dlsym(handle, "DockbenchOpenVideo"));
      if (open) break;
      why = path.string() + ": no DockbenchOpenVideo";
    }
    if (!open && why.empty()) why = std::string(kPluginName) + " not found";
  }
  if (!open) *error = "--video: the video reader cannot be loaded (" + why + ")";
  return open;
}

}  // namespace

std::unique_ptr<VideoReader> OpenVideo(const std::string& path, int stride,
                                       std::string* error) {
  const OpenFunction open = LoadPlugin(error);
  if (!open) return nullptr;
  std::unique_ptr<VideoReader> video;
  {
    io::QuietStderr quiet;
    video.reset(open(path, stride, error));
  }
  if (!video) return nullptr;
  if (video->width_px() > 0 && video->height_px() > 0) {
    const std::string why = io::ImageSizeProblem(video->width_px(), video->height_px());
    if (!why.empty()) {
      *error = path + ": frames of " + why;
      return nullptr;
    }
  }
  return video;
}

}  // namespace dockbench

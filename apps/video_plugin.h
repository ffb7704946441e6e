// The reader of --video, built as a plugin (libdockbench_video.so) that only
// a run with --video loads. It reads with FFmpeg's libraries, over a
// hundred shared libraries with theirs, whose loading and relocation were
// most of the start-up of every other run when OpenCV's videoio was linked
// (`dockbench --version`, `pose --pixels`, image folders):
// docs/benchmarks.md, "Start-up".
#pragma once

#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>

namespace dockbench {

class VideoReader {
 public:
  virtual ~VideoReader() = default;
  // Frames to come after the stride (-1 when the file does not say).
  virtual int total() const = 0;
  // The frame size the file states (0 when it does not before a frame).
  virtual int width_px() const = 0;
  virtual int height_px() const = 0;
  // Frames a second the file states (0 when it does not): a filter's times.
  virtual double fps() const = 0;
  // The next frame after skipping stride - 1; false at the end.
  virtual bool Next(cv::Mat* image) = 0;
  // The time of the frame Next gave last (s, the container's presentation
  // time; NaN when the file does not say): a filter's times where a video
  // drops or repeats frames, which its rate cannot tell.
  virtual double time_s() const = 0;
};

// The plugin's one entry point (C linkage and exported, so dlsym finds it
// by this name): the video opened with FFmpeg, or nullptr and *error
// "<file>: <reason>". The plugin links FFmpeg alone: the caller silences
// the decoders' own messages (io::QuietStderr) and checks the frame size.
extern "C" __attribute__((visibility("default"))) VideoReader* DockbenchOpenVideo(
    const std::string& path, int stride, std::string* error);

// Loads the plugin (io::PluginSymbol: the build tree's or the installed
// tree's lib/dockbench) and opens the video, the decoders silenced; nullptr and *error
// when the plugin cannot be loaded, the video opened or its frame size used.
std::unique_ptr<VideoReader> OpenVideo(const std::string& path, int stride,
                                       std::string* error);

}  // namespace dockbench

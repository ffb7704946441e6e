// Reading images within stated bounds. The dimensions in a file's header are
// checked before anything is decoded (a 69-byte PNG may claim 65535 x 65535),
// the decoders' own messages (libpng's on a truncated file) are kept off
// stderr so that an error stays one line, and every failure is a message
// naming the file, never an exception.
#pragma once

#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dockbench/pose/image_limits.h"

namespace dockbench::io {

// An image file larger than this is not read.
constexpr std::uint64_t kMaxImageFileBytes = 1ull << 30;

struct ImageSize {
  int width_px = 0, height_px = 0;
};

// Width and height from the header of a PNG, JPEG, BMP or PNM (PGM, PPM)
// file; nullopt when the format is another or the header is unreadable.
std::optional<ImageSize> ReadImageHeader(const std::string& path);

// Why an image of this size is refused, or "" when it is within the limits.
std::string ImageSizeProblem(int width_px, int height_px);

// cv::imread(path, flags) after the checks above; an empty Mat and *error =
// "<path>: <reason>" on failure. The decoders are OpenCV's imgcodecs in a
// plugin (io/plugin.h) that the first image read or written loads.
cv::Mat ReadImageFile(const std::string& path, int imread_flags, std::string* error);

// The image in the format of `extension` (".png"), as cv::imencode; false
// and *error on failure.
bool EncodeImage(const std::string& extension, const cv::Mat& image,
                 std::vector<unsigned char>* bytes, std::string* error);
// The image written to `path` in the format its extension names (a file the
// caller stages: this writes it directly); false and *error "<path>: ...".
bool WriteImageFile(const std::string& path, const cv::Mat& image, std::string* error);

// While alive, file descriptor 2 points at /dev/null: for third-party
// decoders that print (libpng, GStreamer). Serialised process-wide.
class QuietStderr {
 public:
  QuietStderr();
  ~QuietStderr();
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_ = -1;
};

// Image files of a folder (sorted by name) or of a glob pattern.
std::vector<std::string> ListImages(const std::string& folder_or_glob);

}  // namespace dockbench::io

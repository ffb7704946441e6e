#include "dockbench/io/image_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>  // IMREAD_UNCHANGED only: no imgcodecs call here
#include <vector>

#include "dockbench/io/file_util.h"
#include "dockbench/io/plugin.h"
#include "image_codecs.h"

namespace dockbench::io {
namespace {

constexpr const char* kCodecsPlugin = "libdockbench_codecs.so";

using DecodeFunction = bool (*)(const std::string&, int, cv::Mat*, std::string*);
using EncodeFunction = bool (*)(const std::string&, const cv::Mat&,
                                std::vector<unsigned char>*, std::string*);

std::mutex& StderrMutex() {
  static std::mutex m;
  return m;
}

std::uint32_t Be32(const unsigned char* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) |
         (std::uint32_t(p[2]) << 8) | p[3];
}
std::uint32_t Le32(const unsigned char* p) {
  return (std::uint32_t(p[3]) << 24) | (std::uint32_t(p[2]) << 16) |
         (std::uint32_t(p[1]) << 8) | p[0];
}

// JPEG: the first start-of-frame marker (SOF0..SOF15 but DHT, JPG, DAC).
std::optional<ImageSize> JpegSize(std::ifstream& in) {
  in.seekg(2);
  for (int markers = 0; markers < 10000 && in; ++markers) {
    int c = in.get();
    if (c != 0xFF) return std::nullopt;
    while (c == 0xFF) c = in.get();
    if (c == EOF) return std::nullopt;
    if (c == 0xD8 || (c >= 0xD0 && c <= 0xD7) || c == 0x01) continue;  // no length
    unsigned char len[2];
    if (!in.read(reinterpret_cast<char*>(len), 2)) return std::nullopt;
    const int length = (len[0] << 8) | len[1];
    if (length < 2) return std::nullopt;
    if (c >= 0xC0 && c <= 0xCF && c != 0xC4 && c != 0xC8 && c != 0xCC) {
      unsigned char sof[5];
      if (!in.read(reinterpret_cast<char*>(sof), 5)) return std::nullopt;
      return ImageSize{(sof[3] << 8) | sof[4], (sof[1] << 8) | sof[2]};
    }
    in.seekg(length - 2, std::ios::cur);
  }
  return std::nullopt;
}

// PNM: "P1".."P6", then width and height as decimal tokens, '#' comments.
std::optional<ImageSize> PnmSize(std::ifstream& in) {
  in.seekg(2);
  long values[2];
  for (long& v : values) {
    int c = in.get();
    while (c != EOF && (std::isspace(c) || c == '#')) {
      if (c == '#')
        while (c != EOF && c != '\n') c = in.get();
      c = in.get();
    }
    if (c == EOF || !std::isdigit(c)) return std::nullopt;
    v = 0;
    for (; c != EOF && std::isdigit(c); c = in.get()) {
      v = v * 10 + (c - '0');
      if (v > (1L << 31)) return std::nullopt;
    }
  }
  return ImageSize{static_cast<int>(std::min(values[0], long(1) << 30)),
                   static_cast<int>(std::min(values[1], long(1) << 30))};
}

enum class Format { kOther, kJpeg, kPng, kBmp };

struct Header {
  Format format = Format::kOther;
  std::optional<ImageSize> size;  // for PNG, JPEG, BMP, PNM when readable
};

// One read of the file's first bytes: its format and the size it claims.
Header ReadHeader(const std::string& path) {
  Header header;
  std::ifstream in(path, std::ios::binary);
  std::array<unsigned char, 26> h{};
  if (!in.read(reinterpret_cast<char*>(h.data()), 2)) return header;
  in.read(reinterpret_cast<char*>(h.data()) + 2, h.size() - 2);
  const auto got = static_cast<std::size_t>(in.gcount()) + 2;
  in.clear();
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (got >= 8 && std::memcmp(h.data(), kPng, 8) == 0) {
    header.format = Format::kPng;
    if (got >= 24 && std::memcmp(h.data() + 12, "IHDR", 4) == 0) {
      const std::uint32_t w = Be32(h.data() + 16), hh = Be32(h.data() + 20);
      header.size = ImageSize{static_cast<int>(std::min<std::uint32_t>(w, 1u << 30)),
                              static_cast<int>(std::min<std::uint32_t>(hh, 1u << 30))};
    }
  } else if (h[0] == 0xFF && h[1] == 0xD8) {
    header.format = Format::kJpeg;
    header.size = JpegSize(in);
  } else if (got >= 26 && h[0] == 'B' && h[1] == 'M') {
    header.format = Format::kBmp;
    const std::int64_t w = static_cast<std::int32_t>(Le32(h.data() + 18));
    const std::int64_t hh =
        static_cast<std::int32_t>(Le32(h.data() + 22));  // negative: top-down
    header.size =
        ImageSize{static_cast<int>(std::min<std::int64_t>(std::abs(w), 1 << 30)),
                  static_cast<int>(std::min<std::int64_t>(std::abs(hh), 1 << 30))};
  } else if (h[0] == 'P' && h[1] >= '1' && h[1] <= '6') {
    header.size = PnmSize(in);
  }
  return header;
}

// The footage's JPEGs, dockbench's PNGs and plain BMPs, read as they are, without the
// plugin (image_codecs.h); false: the plugin's to decode.
bool ReadDirectly(const std::string& path, Format format, int imread_flags,
                  cv::Mat* image) {
  if (imread_flags != cv::IMREAD_UNCHANGED) return false;
  switch (format) {
    case Format::kJpeg:
      return codecs::ReadJpeg(path, image);
    case Format::kPng:
      return codecs::ReadPng(path, image);
    case Format::kBmp:
      return codecs::ReadBmp(path, image);
    case Format::kOther:
      break;
  }
  return false;
}

}  // namespace

std::optional<ImageSize> ReadImageHeader(const std::string& path) {
  return ReadHeader(path).size;
}

std::string ImageSizeProblem(int width_px, int height_px) {
  const std::string size =
      std::to_string(width_px) + " x " + std::to_string(height_px) + " px";
  if (width_px <= 0 || height_px <= 0) return "the header gives " + size;
  if (width_px > kMaxImageSidePx || height_px > kMaxImageSidePx)
    return size + ", above the limit of " + std::to_string(kMaxImageSidePx) +
           " px a side";
  if (static_cast<std::int64_t>(width_px) * height_px > kMaxImagePixels)
    return size + ", above the limit of " + std::to_string(kMaxImagePixels / 1000000) +
           " megapixels";
  return "";
}

cv::Mat ReadImageFile(const std::string& path, int imread_flags, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = path + ": " + why;
    return cv::Mat();
  };
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return fail(std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    return fail(S_ISDIR(st.st_mode) ? "is a directory" : "not a regular file");
  if (static_cast<std::uint64_t>(st.st_size) > kMaxImageFileBytes)
    return fail("larger than the " + std::to_string(kMaxImageFileBytes >> 20) +
                " MiB an image file may have");
  const Header header = ReadHeader(path);
  if (header.size) {
    const std::string why =
        ImageSizeProblem(header.size->width_px, header.size->height_px);
    if (!why.empty()) return fail("not decoded: " + why);
  }
  cv::Mat image;
  if (!ReadDirectly(path, header.format, imread_flags, &image)) {
    std::string why_not;
    const auto decode = reinterpret_cast<DecodeFunction>(
        PluginSymbol(kCodecsPlugin, "DockbenchDecodeImage", &why_not));
    if (!decode) return fail("the image codecs cannot be loaded (" + why_not + ")");
    QuietStderr quiet;
    if (!decode(path, imread_flags, &image, &why_not)) return fail(why_not);
  }
  if (image.empty())
    return fail(
        "cannot read as an image (truncated, or not an image format OpenCV reads)");
  const std::string why = ImageSizeProblem(image.cols, image.rows);
  if (!why.empty()) return fail(why);
  return image;
}

bool EncodeImage(const std::string& extension, const cv::Mat& image,
                 std::vector<unsigned char>* bytes, std::string* error) {
  if (LowerAscii(extension) == ".png" && codecs::EncodePng(image, bytes)) return true;
  std::string why;
  const auto encode = reinterpret_cast<EncodeFunction>(
      PluginSymbol(kCodecsPlugin, "DockbenchEncodeImage", &why));
  if (!encode) {
    if (error) *error = "the image codecs cannot be loaded (" + why + ")";
    return false;
  }
  QuietStderr quiet;
  if (encode(extension, image, bytes, &why)) return true;
  if (error) *error = why;
  return false;
}

bool WriteImageFile(const std::string& path, const cv::Mat& image, std::string* error) {
  const auto dot = path.find_last_of('.');
  std::vector<unsigned char> bytes;
  if (dot == std::string::npos || !EncodeImage(path.substr(dot), image, &bytes, error)) {
    if (error && dot == std::string::npos) *error = "no extension to name the format";
    if (error) *error = path + ": " + *error;
    return false;
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  out.flush();
  if (!out) {
    if (error) *error = path + ": cannot write (disk full?)";
    return false;
  }
  return true;
}

QuietStderr::QuietStderr() {
  StderrMutex().lock();
  std::fflush(stderr);
  saved_ = ::dup(STDERR_FILENO);
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) {
    ::dup2(null, STDERR_FILENO);
    ::close(null);
  }
}

QuietStderr::~QuietStderr() {
  std::fflush(stderr);
  if (saved_ >= 0) {
    ::dup2(saved_, STDERR_FILENO);
    ::close(saved_);
  }
  StderrMutex().unlock();
}

std::vector<std::string> ListImages(const std::string& folder_or_glob) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  std::error_code ec;
  if (fs::is_directory(folder_or_glob, ec)) {
    // An entry whose type cannot be told (a link loop, a dangling link) is
    // listed: reading it fails, and that frame is reported unreadable while
    // the run goes on. Folders are not listed.
    for (fs::directory_iterator it(folder_or_glob, ec), end; !ec && it != end;
         it.increment(ec)) {
      const fs::directory_entry& e = *it;
      std::error_code type_ec;
      if (e.is_directory(type_ec) && !type_ec) continue;
      const std::string ext = LowerAscii(e.path().extension().string());
      if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" ||
          ext == ".tif" || ext == ".tiff" || ext == ".pgm" || ext == ".ppm")
        out.push_back(e.path().string());
    }
  } else {
    std::vector<cv::String> found;
    try {
      cv::glob(folder_or_glob, found, false);
    } catch (const cv::Exception&) {
      found.clear();  // a pattern in a missing folder matches nothing
    }
    for (const auto& f : found) out.push_back(f);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace dockbench::io

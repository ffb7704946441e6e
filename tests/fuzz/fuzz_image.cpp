// Image files: arbitrary bytes through the header check and the decoder.
// Whatever the bytes claim, nothing beyond the stated limits is decoded and
// every failure is a message naming the file.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "dockbench/io/image_io.h"
#include "dockbench/io/seed.h"
#include "fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  static const std::string path =
      "/tmp/dockbench_fuzz_image_" + std::to_string(::getpid());
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  if (const auto header = dockbench::io::ReadImageHeader(path)) {
    FUZZ_CHECK(header->width_px >= 0 && header->height_px >= 0);
  }
  std::string error;
  const cv::Mat image = dockbench::io::ReadImageFile(path, cv::IMREAD_UNCHANGED, &error);
  if (image.empty()) {
    FUZZ_CHECK(error.rfind(path + ": ", 0) == 0);
  } else {
    FUZZ_CHECK(dockbench::io::ImageSizeProblem(image.cols, image.rows).empty());
  }
  // The same bytes as a seed: accepted only as plain decimal digits in range.
  const std::string text(reinterpret_cast<const char*>(data),
                         std::min<std::size_t>(size, 32));
  std::uint64_t seed = 0;
  if (dockbench::io::ParseSeed(text, &seed)) {
    FUZZ_CHECK(!text.empty() &&
               text.find_first_not_of("0123456789") == std::string::npos);
    FUZZ_CHECK(std::to_string(seed) ==
               text.substr(text.find_first_not_of('0') == std::string::npos
                               ? text.size() - 1
                               : text.find_first_not_of('0')));
  }
  return 0;
}

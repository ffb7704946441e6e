#include "dockbench/io/frame_reader.h"

#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>  // IMREAD_* only: decoding is the codecs plugin's

#include "dockbench/io/image_io.h"

namespace dockbench::io {

FrameReader ImageFileReader(std::vector<std::string> paths) {
  auto files = std::make_shared<std::vector<std::string>>(std::move(paths));
  auto next = std::make_shared<std::size_t>(0);
  return [files, next](std::string* name, cv::Mat* image, std::string* error) {
    error->clear();
    if (*next >= files->size()) return false;
    const std::string& path = (*files)[(*next)++];
    *name = std::filesystem::path(path).filename().string();
    *image = ReadImageFile(path, cv::IMREAD_UNCHANGED, error);
    return true;
  };
}

}  // namespace dockbench::io

// libdockbench_codecs.so: OpenCV's imgcodecs behind io's image reading and
// writing (image_io.h), loaded by the first image read or written. imgcodecs
// links GDAL and its tree (about 117 shared libraries): a run without images
// (`pose --pixels`, `--version`, the studies) no longer loads them.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#define DOCKBENCH_EXPORT extern "C" __attribute__((visibility("default")))

DOCKBENCH_EXPORT const char* DockbenchPluginAbi() { return DOCKBENCH_PLUGIN_ABI; }

DOCKBENCH_EXPORT bool DockbenchDecodeImage(const std::string& path, int flags,
                                           cv::Mat* image, std::string* error) {
  try {
    *image = cv::imread(path, flags);
  } catch (const cv::Exception& e) {
    *error = "cannot decode (" + std::string(e.err) + ")";
    return false;
  }
  return true;
}

DOCKBENCH_EXPORT bool DockbenchEncodeImage(const std::string& extension,
                                           const cv::Mat& image,
                                           std::vector<unsigned char>* bytes,
                                           std::string* error) {
  try {
    if (cv::imencode(extension, image, *bytes)) return true;
    *error = "cannot encode as " + extension;
  } catch (const cv::Exception& e) {
    *error = "cannot encode as " + extension + " (" + std::string(e.err) + ")";
  }
  return false;
}

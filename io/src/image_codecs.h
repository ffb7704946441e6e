// JPEG, PNG and plain BMP read (and PNG written) with libjpeg-turbo and libpng, the
// libraries OpenCV's imgcodecs itself uses, with the same settings, so
// that the pixels and the PNG bytes are the same as cv::imread /
// cv::imencode give (tests/io/image_codecs_test.cpp compares them): the
// formats of the footage, the renders and the annotated frames then need no
// plugin (image_io.h). Internal to io.
#pragma once

#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace dockbench::io::codecs {

// The file decoded as cv::imread(path, IMREAD_UNCHANGED) would: false when
// the file is not a JPEG (or PNG) of the kinds read here (a CMYK JPEG, a
// palette or transparent PNG) or does not decode: the caller then asks the
// codecs plugin, which says why.
bool ReadJpeg(const std::string& path, cv::Mat* image);
bool ReadPng(const std::string& path, cv::Mat* image);
// Uncompressed 24-bit BMP (BI_RGB, either row order), which renders are
// often converted to: the rest (palettes, bit fields, RLE, 32 bits) is the
// plugin's, whose 140 libraries cost a one-frame run 0.1 s.
bool ReadBmp(const std::string& path, cv::Mat* image);

// 8- or 16-bit, 1, 3 or 4 channels (BGR order), as cv::imencode(".png")
// with its defaults; false for other images.
bool EncodePng(const cv::Mat& image, std::vector<unsigned char>* bytes);

}  // namespace dockbench::io::codecs

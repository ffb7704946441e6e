#include "image_codecs.h"

#include <jpeglib.h>
#include <png.h>

#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace dockbench::io::codecs {
namespace {

// libjpeg reports a fatal error by calling error_exit, which must not
// return: it jumps back to the decoder.
struct JpegError {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
};

[[noreturn]] void JpegErrorExit(j_common_ptr info) {
  std::longjmp(reinterpret_cast<JpegError*>(info->err)->jump, 1);
}

void JpegQuiet(j_common_ptr) {}  // warnings (corrupt data) are not printed

struct FileCloser {
  std::FILE* file;
  ~FileCloser() {
    if (file) std::fclose(file);
  }
};

}  // namespace

bool ReadJpeg(const std::string& path, cv::Mat* image) {
  FileCloser in{std::fopen(path.c_str(), "rb")};
  if (!in.file) return false;
  jpeg_decompress_struct info;
  JpegError error;
  info.err = jpeg_std_error(&error.manager);
  error.manager.error_exit = JpegErrorExit;
  error.manager.output_message = JpegQuiet;
  // Nothing with a destructor is made between here and the last libjpeg call.
  if (setjmp(error.jump)) {
    jpeg_destroy_decompress(&info);
    return false;
  }
  jpeg_create_decompress(&info);
  jpeg_stdio_src(&info, in.file);
  jpeg_read_header(&info, TRUE);
  if (info.num_components != 1 && info.num_components != 3) {
    jpeg_destroy_decompress(&info);
    return false;  // CMYK and others: imgcodecs converts them its own way
  }
  const bool colour = info.num_components == 3;
  info.out_color_space = colour ? JCS_EXT_BGR : JCS_GRAYSCALE;
  image->create(static_cast<int>(info.image_height), static_cast<int>(info.image_width),
                colour ? CV_8UC3 : CV_8UC1);
  jpeg_start_decompress(&info);
  while (info.output_scanline < info.output_height) {
    JSAMPROW row = image->ptr<unsigned char>(static_cast<int>(info.output_scanline));
    jpeg_read_scanlines(&info, &row, 1);
  }
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
  return true;
}

bool ReadBmp(const std::string& path, cv::Mat* image) {
  FileCloser in{std::fopen(path.c_str(), "rb")};
  if (!in.file) return false;
  unsigned char h[54];
  if (std::fread(h, 1, sizeof h, in.file) != sizeof h || h[0] != 'B' || h[1] != 'M')
    return false;
  auto le32 = [&](int at) {
    return std::uint32_t(h[at]) | std::uint32_t(h[at + 1]) << 8 |
           std::uint32_t(h[at + 2]) << 16 | std::uint32_t(h[at + 3]) << 24;
  };
  const std::uint32_t offset = le32(10), dib = le32(14), compression = le32(30);
  const std::int64_t width = static_cast<std::int32_t>(le32(18));
  const std::int64_t height = static_cast<std::int32_t>(le32(22));
  const int planes = h[26] | h[27] << 8, bits = h[28] | h[29] << 8;
  // BITMAPINFOHEADER or its V4/V5 extensions, as imgcodecs reads them.
  if ((dib != 40 && dib != 108 && dib != 124) || planes != 1 || bits != 24 ||
      compression != 0 || width <= 0 || height == 0 || width > (1 << 30) ||
      std::abs(height) > (1 << 30) || offset < 14 + dib)
    return false;
  const int rows = static_cast<int>(std::abs(height)), cols = static_cast<int>(width);
  const long stride = (cols * 3L + 3) / 4 * 4;
  if (std::fseek(in.file, 0, SEEK_END) != 0 ||
      std::ftell(in.file) < static_cast<long>(offset) + stride * rows ||
      std::fseek(in.file, static_cast<long>(offset), SEEK_SET) != 0)
    return false;  // a short file: imgcodecs' to fill or refuse
  image->create(rows, cols, CV_8UC3);
  const std::size_t row_bytes = static_cast<std::size_t>(cols) * 3;
  const std::size_t padding = static_cast<std::size_t>(stride) - row_bytes;
  for (int r = 0; r < rows; ++r) {
    // Bottom-up unless the height is negative; the file's order is BGR.
    unsigned char* row = image->ptr<unsigned char>(height > 0 ? rows - 1 - r : r);
    unsigned char pad[3];
    if (std::fread(row, 1, row_bytes, in.file) != row_bytes ||
        std::fread(pad, 1, padding, in.file) != padding)
      return false;
  }
  return true;
}

namespace {

void PngQuietWarning(png_structp, png_const_charp) {}

// The header, and the transformations that give imread's layout; false on a
// libpng error or a kind read by the plugin. Each step with a setjmp holds
// only locals without destructors.
bool ReadPngHeader(png_structp png, png_infop info, int* width, int* height, int* type) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  png_uint_32 w = 0, h = 0;
  int bit_depth = 0, colour_type = 0;
  png_get_IHDR(png, info, &w, &h, &bit_depth, &colour_type, nullptr, nullptr, nullptr);
  // Gray, RGB, RGBA of 8 or 16 bits, without tRNS: what dockbench writes and
  // cameras give. Palettes, gray+alpha, transparency: the plugin's.
  int channels = 0;
  if (colour_type == PNG_COLOR_TYPE_GRAY) channels = 1;
  if (colour_type == PNG_COLOR_TYPE_RGB) channels = 3;
  if (colour_type == PNG_COLOR_TYPE_RGB_ALPHA) channels = 4;
  if (channels == 0 || (bit_depth != 8 && bit_depth != 16) ||
      png_get_valid(png, info, PNG_INFO_tRNS) || w > (1u << 30) || h > (1u << 30))
    return false;
  if (bit_depth == 16) png_set_swap(png);  // little-endian samples
  if (channels > 1) png_set_bgr(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  *width = static_cast<int>(w);
  *height = static_cast<int>(h);
  *type = CV_MAKETYPE(bit_depth == 16 ? CV_16U : CV_8U, channels);
  return true;
}

bool ReadPngImage(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

}  // namespace

bool ReadPng(const std::string& path, cv::Mat* image) {
  FileCloser in{std::fopen(path.c_str(), "rb")};
  if (!in.file) return false;
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, PngQuietWarning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  bool ok = false;
  int width = 0, height = 0, type = 0;
  if (info) {
    png_init_io(png, in.file);
    ok = ReadPngHeader(png, info, &width, &height, &type);
  }
  if (ok) {
    image->create(height, width, type);
    std::vector<png_bytep> rows(static_cast<std::size_t>(height));
    for (int y = 0; y < height; ++y)
      rows[static_cast<std::size_t>(y)] = image->ptr<png_byte>(y);
    ok = ReadPngImage(png, info, rows.data());
  }
  png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
  if (!ok) image->release();
  return ok;
}

namespace {

void PngAppend(png_structp png, png_bytep data, png_size_t size) {
  auto* bytes = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(png));
  bytes->insert(bytes->end(), data, data + size);
}
void PngFlush(png_structp) {}

bool WritePngRows(png_structp png, png_infop info, const cv::Mat& image,
                  std::vector<png_bytep>* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  const int channels = image.channels();
  // imencode's defaults: the SUB filter, zlib's fastest level, RLE.
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_compression_level(png, 1);
  png_set_compression_strategy(png, 3);  // Z_RLE
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols),
               static_cast<png_uint_32>(image.rows), image.depth() == CV_16U ? 16 : 8,
               channels == 1   ? PNG_COLOR_TYPE_GRAY
               : channels == 3 ? PNG_COLOR_TYPE_RGB
                               : PNG_COLOR_TYPE_RGB_ALPHA,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_set_bgr(png);
  if (image.depth() == CV_16U) png_set_swap(png);
  png_write_image(png, rows->data());
  png_write_end(png, info);
  return true;
}

}  // namespace

bool EncodePng(const cv::Mat& image, std::vector<unsigned char>* bytes) {
  const int channels = image.channels();
  if ((image.depth() != CV_8U && image.depth() != CV_16U) ||
      (channels != 1 && channels != 3 && channels != 4) || image.empty())
    return false;
  bytes->clear();
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.rows));
  for (int y = 0; y < image.rows; ++y)
    rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(image.ptr<png_byte>(y));
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, PngQuietWarning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  bool ok = false;
  if (info) {
    png_set_write_fn(png, bytes, PngAppend, PngFlush);
    ok = WritePngRows(png, info, image, &rows);
  }
  png_destroy_write_struct(&png, info ? &info : nullptr);
  return ok;
}

}  // namespace dockbench::io::codecs

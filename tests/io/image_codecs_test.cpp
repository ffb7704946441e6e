// io reads the footage's JPEGs and dockbench's PNGs with libjpeg-turbo and
// libpng itself (io/src/image_codecs.h) and writes PNGs the same way: the
// pixels must be cv::imread's and the PNG bytes cv::imencode's, bit for
// bit, or every report would change with the reader.
#include "image_codecs.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "dockbench/io/image_io.h"
#include "fixtures.h"

namespace dockbench::io {
namespace {

namespace fs = std::filesystem;

bool Identical(const cv::Mat& a, const cv::Mat& b) {
  return a.type() == b.type() && a.size() == b.size() &&
         (a.empty() || cv::countNonZero(cv::Mat(a != b).reshape(1)) == 0);
}

// Images of every kind read here: gray, BGR, BGRA, 8 and 16 bits, with
// structure (a gradient and noise) so that a wrong byte order shows.
std::vector<cv::Mat> Kinds() {
  std::vector<cv::Mat> kinds;
  cv::RNG rng(7);
  for (int depth : {CV_8U, CV_16U})
    for (int channels : {1, 3, 4}) {
      cv::Mat m(37, 53, CV_MAKETYPE(depth, channels));
      rng.fill(m, cv::RNG::UNIFORM, 0, depth == CV_8U ? 256 : 65536);
      kinds.push_back(m);
    }
  return kinds;
}

class ImageCodecs : public ::testing::Test {
 protected:
  // A folder of each test's own: ctest runs this suite's tests side by side,
  // and one folder shared by them was removed under a test still reading it.
  void SetUp() override { dir = test_fixtures::ScratchDir("dockbench_image_codecs"); }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
};

TEST_F(ImageCodecs, PngsReadAndWriteAsImgcodecsDoes) {
  int k = 0;
  for (const cv::Mat& m : Kinds()) {
    std::vector<unsigned char> ours, theirs;
    ASSERT_TRUE(codecs::EncodePng(m, &ours)) << k;
    ASSERT_TRUE(cv::imencode(".png", m, theirs)) << k;
    EXPECT_EQ(ours, theirs) << "image kind " << k;
    const fs::path path = dir / ("kind" + std::to_string(k++) + ".png");
    ASSERT_TRUE(cv::imwrite(path.string(), m));
    cv::Mat read;
    ASSERT_TRUE(codecs::ReadPng(path.string(), &read)) << path;
    EXPECT_TRUE(Identical(read, cv::imread(path.string(), cv::IMREAD_UNCHANGED))) << path;
    EXPECT_TRUE(Identical(read, m)) << path;
  }
  // A kind left to the plugin (palette, transparency, gray with alpha) is
  // not read here, and ReadImageFile still reads it through the plugin.
  cv::Mat gray_alpha(8, 8, CV_8UC2, cv::Scalar(10, 200));
  std::vector<unsigned char> bytes;
  EXPECT_FALSE(codecs::EncodePng(gray_alpha, &bytes));
  EXPECT_FALSE(codecs::EncodePng(cv::Mat(4, 4, CV_32FC1), &bytes));
}

TEST_F(ImageCodecs, JpegsReadAsImgcodecsDoes) {
  for (int channels : {1, 3}) {
    cv::Mat m(61, 47, CV_8UC(channels));
    cv::RNG(3).fill(m, cv::RNG::UNIFORM, 0, 256);
    const fs::path path = dir / ("c" + std::to_string(channels) + ".jpg");
    ASSERT_TRUE(cv::imwrite(path.string(), m));
    cv::Mat read;
    ASSERT_TRUE(codecs::ReadJpeg(path.string(), &read)) << path;
    EXPECT_TRUE(Identical(read, cv::imread(path.string(), cv::IMREAD_UNCHANGED))) << path;
  }
  // A truncated file: libjpeg fills the rest, as imread does, or both fail.
  const fs::path whole = dir / "c3.jpg", cut = dir / "cut.jpg";
  fs::copy_file(whole, cut);
  fs::resize_file(cut, fs::file_size(whole) / 2);
  cv::Mat read;
  const bool ours = codecs::ReadJpeg(cut.string(), &read);
  const cv::Mat theirs = cv::imread(cut.string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(ours, !theirs.empty());
  if (ours) {
    EXPECT_TRUE(Identical(read, theirs));
  }
  // Not a JPEG at all: refused, not a crash.
  std::FILE* f = std::fopen((dir / "junk.jpg").c_str(), "wb");
  std::fputs("\xFF\xD8\xFF junk", f);
  std::fclose(f);
  EXPECT_FALSE(codecs::ReadJpeg((dir / "junk.jpg").string(), &read));
}

// A BMP as render's PNGs are often converted (Pillow, imwrite): 24 bits,
// rows padded to 4 bytes, bottom-up or (negative height) top-down.
TEST_F(ImageCodecs, PlainBmpsReadAsImgcodecsDoes) {
  for (int width : {1, 2, 53, 64}) {
    cv::Mat m(9, width, CV_8UC3);
    cv::RNG(width).fill(m, cv::RNG::UNIFORM, 0, 256);
    const fs::path path = dir / ("w" + std::to_string(width) + ".bmp");
    ASSERT_TRUE(cv::imwrite(path.string(), m));
    cv::Mat read;
    ASSERT_TRUE(codecs::ReadBmp(path.string(), &read)) << path;
    EXPECT_TRUE(Identical(read, cv::imread(path.string(), cv::IMREAD_UNCHANGED))) << path;
    EXPECT_TRUE(Identical(read, m)) << path;
  }
  // Top-down: the same rows in file order, the height negated.
  cv::Mat m(5, 7, CV_8UC3);
  cv::RNG(11).fill(m, cv::RNG::UNIFORM, 0, 256);
  const fs::path up = dir / "up.bmp", down = dir / "down.bmp";
  ASSERT_TRUE(cv::imwrite(up.string(), m));
  std::vector<char> bytes(fs::file_size(up));
  std::FILE* f = std::fopen(up.c_str(), "rb");
  ASSERT_EQ(std::fread(bytes.data(), 1, bytes.size(), f), bytes.size());
  std::fclose(f);
  const std::size_t offset = static_cast<unsigned char>(bytes[10]), stride = 24;
  std::vector<char> flipped(bytes.begin(), bytes.begin() + offset);
  for (int r = 4; r >= 0; --r)
    flipped.insert(flipped.end(), bytes.begin() + offset + r * stride,
                   bytes.begin() + offset + (r + 1) * stride);
  const std::int32_t negative = -5;
  std::memcpy(flipped.data() + 22, &negative, 4);  // little-endian here
  f = std::fopen(down.c_str(), "wb");
  std::fwrite(flipped.data(), 1, flipped.size(), f);
  std::fclose(f);
  cv::Mat read;
  ASSERT_TRUE(codecs::ReadBmp(down.string(), &read));
  EXPECT_TRUE(Identical(read, m));
  EXPECT_TRUE(Identical(read, cv::imread(down.string(), cv::IMREAD_UNCHANGED)));
  // Gray (a palette), 32 bits and a cut file are the plugin's, and
  // ReadImageFile still reads each as imread does.
  const fs::path gray = dir / "gray.bmp", cut = dir / "cut.bmp";
  ASSERT_TRUE(cv::imwrite(gray.string(), cv::Mat(6, 6, CV_8UC1, cv::Scalar(77))));
  EXPECT_FALSE(codecs::ReadBmp(gray.string(), &read));
  fs::copy_file(up, cut);
  fs::resize_file(cut, fs::file_size(up) - 10);
  EXPECT_FALSE(codecs::ReadBmp(cut.string(), &read));
  for (const fs::path& p : {gray, up, down}) {
    std::string error;
    EXPECT_TRUE(Identical(ReadImageFile(p.string(), cv::IMREAD_UNCHANGED, &error),
                          cv::imread(p.string(), cv::IMREAD_UNCHANGED)))
        << p << " " << error;
  }
}

// The bundled JPEGs, and with DOCKBENCH_SHARED_DATA every JPEG and PNG of the
// real sets (the pool footage, the calibration views, the dome port):
// ReadImageFile's pixels are imread's.
TEST_F(ImageCodecs, EveryRealImageReadsAsImgcodecsReadsIt) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(DOCKBENCH_FIXTURES_DIR))
    files.push_back(e.path().string());
  if (const char* shared = std::getenv("DOCKBENCH_SHARED_DATA"))
    for (const auto& e : fs::recursive_directory_iterator(shared))
      files.push_back(e.path().string());
  int compared = 0;
  for (const auto& path : files) {
    std::string ext = fs::path(path).extension().string();
    for (char& c : ext)
      c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".jpg" && ext != ".jpeg" && ext != ".png") continue;
    std::string error;
    const cv::Mat ours = ReadImageFile(path, cv::IMREAD_UNCHANGED, &error);
    const cv::Mat theirs = cv::imread(path, cv::IMREAD_UNCHANGED);
    EXPECT_TRUE(Identical(ours, theirs)) << path << " " << error;
    ++compared;
  }
  EXPECT_GE(compared, 19);
  std::printf("[ image codecs ] %d files read as imread reads them\n", compared);
}

}  // namespace
}  // namespace dockbench::io

// io reads the footage's JPEGs and dockbench's PNGs with libjpeg-turbo and
// libpng itself (io/src/image_codecs.h) and writes PNGs the same way: the
// pixels must be cv::imread's and the PNG bytes cv::imencode's, bit for
// bit, or every report would change with the reader.
#include "image_codecs.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "dockbench/io/image_io.h"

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
  void SetUp() override {
    dir = fs::temp_directory_path() / "dockbench_image_codecs";
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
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

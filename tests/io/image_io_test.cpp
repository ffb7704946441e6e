// Image files (io/image_io.h, io/frame_reader.h): headers read before any
// decoding, every failure one message naming the file, folders listed in
// name order, frames read in the order given.
#include "dockbench/io/image_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "dockbench/io/frame_reader.h"
#include "fixtures.h"

namespace dockbench::io {
namespace {

namespace fs = std::filesystem;

fs::path Scratch() { return test_fixtures::ScratchDir("dockbench_image_io"); }

void WritePng(const fs::path& path, int width, int height, int type = CV_8UC3) {
  ASSERT_TRUE(cv::imwrite(path.string(), cv::Mat(height, width, type, cv::Scalar(7))));
}

TEST(ImageIo, TheHeaderGivesTheSizeAndAGoodFileReads) {
  const fs::path dir = Scratch();
  WritePng(dir / "a.png", 64, 48);
  const auto size = ReadImageHeader((dir / "a.png").string());
  ASSERT_TRUE(size);
  EXPECT_EQ(size->width_px, 64);
  EXPECT_EQ(size->height_px, 48);
  std::string error = "stale";
  const cv::Mat image =
      ReadImageFile((dir / "a.png").string(), cv::IMREAD_UNCHANGED, &error);
  ASSERT_FALSE(image.empty()) << error;
  EXPECT_EQ(image.cols, 64);
  EXPECT_EQ(image.channels(), 3);
  EXPECT_EQ(ImageSizeProblem(64, 48), "");
  EXPECT_NE(ImageSizeProblem(0, 48), "");
  EXPECT_NE(ImageSizeProblem(kMaxImageSidePx + 1, 10), "");
  fs::remove_all(dir);
}

TEST(ImageIo, MissingTruncatedAndForeignFilesAreOneMessageNamingTheFile) {
  const fs::path dir = Scratch();
  WritePng(dir / "whole.png", 64, 48);
  std::ifstream in(dir / "whole.png", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::ofstream(dir / "cut.png", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  std::ofstream(dir / "notes.png") << "not an image\n";
  for (const std::string name : {"missing.png", "cut.png", "notes.png"}) {
    std::string error;
    const std::string path = (dir / name).string();
    EXPECT_TRUE(ReadImageFile(path, cv::IMREAD_COLOR, &error).empty()) << name;
    EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
  fs::remove_all(dir);
}

TEST(ImageIo, AFolderListsItsImagesInNameOrderAndTheReaderKeepsThatOrder) {
  const fs::path dir = Scratch();
  WritePng(dir / "b.png", 8, 8);
  WritePng(dir / "a.png", 8, 8);
  WritePng(dir / "c.png", 8, 8, CV_8UC1);
  std::ofstream(dir / "readme.txt") << "not listed\n";
  const std::vector<std::string> listed = ListImages(dir.string());
  ASSERT_EQ(listed.size(), 3u);
  EXPECT_EQ(fs::path(listed[0]).filename(), "a.png");
  EXPECT_EQ(fs::path(listed[2]).filename(), "c.png");
  std::ofstream(dir / "d.png") << "broken\n";
  FrameReader read = ImageFileReader(
      {(dir / "c.png").string(), (dir / "d.png").string(), (dir / "a.png").string()});
  std::string name, error;
  cv::Mat image;
  ASSERT_TRUE(read(&name, &image, &error));
  EXPECT_EQ(name, "c.png");
  EXPECT_EQ(image.channels(), 1);  // unchanged depth and channels
  EXPECT_TRUE(error.empty());
  ASSERT_TRUE(read(&name, &image, &error));  // a bad frame does not end the source
  EXPECT_TRUE(image.empty());
  EXPECT_NE(error.find("d.png"), std::string::npos);
  ASSERT_TRUE(read(&name, &image, &error));
  EXPECT_EQ(name, "a.png");
  EXPECT_TRUE(error.empty());
  EXPECT_FALSE(read(&name, &image, &error));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dockbench::io

#include "dockbench/calib/view_set.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dockbench/calib/detect.h"
#include "dockbench/io/image_io.h"
#include "fixtures.h"
#include "test_data.h"

namespace dockbench::calib {
namespace {

namespace fs = std::filesystem;
const std::string kLeftFolder =
    std::string(DOCKBENCH_FIXTURES_DIR) + "/calib/opencv-left";

fs::path ViewSetScratch() { return test_fixtures::ScratchDir("dockbench_view_set"); }

// The 13 real views of the OpenCV sample board: every one found, in the
// order ListImages gives, each view pointing at its detection; a second run
// through the cache takes every detection from it and gives the same corners.
TEST(ViewSet, FindsTheBoardInEveryViewAndTheCacheGivesTheSame) {
  const CalibrationTarget board = test_data::OpenCvLeftBoard();
  const fs::path dir = ViewSetScratch();
  ViewSetOptions options;
  options.cache_path = (dir / "cache.json").string();
  int calls = 0;
  options.progress = [&](int index, int total, const std::string&) {
    EXPECT_EQ(index, calls++);
    EXPECT_EQ(total, 13);
  };
  const ViewSet first = DetectViewsInImages(kLeftFolder, board, options);
  ASSERT_TRUE(first.ok()) << first.message;
  EXPECT_EQ(calls, 13);
  ASSERT_EQ(first.all.size(), 13u);
  ASSERT_EQ(first.views.size(), 13u);
  EXPECT_EQ(first.width_px, 640);
  EXPECT_EQ(first.height_px, 480);
  EXPECT_EQ(first.cached, 0);
  for (std::size_t v = 0; v < first.views.size(); ++v)
    EXPECT_EQ(first.views[v].name, first.all[first.detection_of_view[v]].image_path);

  std::ofstream(options.cache_path) << first.cache_json;
  options.progress = nullptr;
  const ViewSet second = DetectViewsInImages(kLeftFolder, board, options);
  ASSERT_TRUE(second.ok()) << second.message;
  EXPECT_EQ(second.cached, 13);
  EXPECT_TRUE(second.cache_note.empty()) << second.cache_note;
  ASSERT_EQ(second.views.size(), first.views.size());
  for (std::size_t v = 0; v < first.views.size(); ++v)
    for (std::size_t k = 0; k < first.views[v].image_points_px.size(); ++k)
      EXPECT_LT(
          (first.views[v].image_points_px[k] - second.views[v].image_points_px[k]).norm(),
          1e-9);
  fs::remove_all(dir);
}

// Frames handed over one by one (a video, a camera): the same views as from
// the files, and a frame that cannot be decoded ends the run naming it.
TEST(ViewSet, FramesFromAReaderAndAnUndecodableFrame) {
  const CalibrationTarget board = test_data::OpenCvLeftBoard();
  const std::vector<std::string> files = io::ListImages(kLeftFolder);
  std::size_t next = 0;
  const io::FrameReader reader = [&](std::string* name, cv::Mat* image,
                                     std::string* error) {
    if (next == 4) return false;
    *name = "frame " + std::to_string(next);
    *image = cv::imread(files[next++], cv::IMREAD_UNCHANGED);
    error->clear();
    return true;
  };
  const ViewSet set = DetectViewsInFrames(reader, 4, "clip.avi", "stamp", board, {});
  ASSERT_TRUE(set.ok()) << set.message;
  EXPECT_EQ(set.views.size(), 4u);
  EXPECT_EQ(set.views[2].name, "frame 2");

  next = 0;
  const io::FrameReader broken = [&](std::string* name, cv::Mat* image,
                                     std::string* error) {
    if (next == 3) return false;
    *name = "frame " + std::to_string(next);
    *image = next++ == 1 ? cv::Mat() : cv::imread(files[0], cv::IMREAD_UNCHANGED);
    *error = image->empty() ? "cannot decode" : "";
    return true;
  };
  const ViewSet bad = DetectViewsInFrames(broken, -1, "clip.avi", "stamp", board, {});
  EXPECT_EQ(bad.status, ViewSetStatus::kUnreadableInput);
  EXPECT_EQ(bad.message.rfind("frame 1: ", 0), 0u) << bad.message;

  const io::FrameReader none = [](std::string*, cv::Mat*, std::string*) { return false; };
  const ViewSet empty = DetectViewsInFrames(none, 0, "clip.avi", "stamp", board, {});
  EXPECT_EQ(empty.status, ViewSetStatus::kUnreadableInput);
  EXPECT_EQ(empty.message, "clip.avi: no frame could be decoded");
}

// Each failure has its status and a message naming the file.
TEST(ViewSet, BadInputGetsAStatusNamingTheFile) {
  const CalibrationTarget board = test_data::OpenCvLeftBoard();
  const fs::path dir = ViewSetScratch();
  const std::vector<std::string> files = io::ListImages(kLeftFolder);

  const ViewSet none = DetectViewsInImages((dir / "nothing").string(), board, {});
  EXPECT_EQ(none.status, ViewSetStatus::kNoImages);
  EXPECT_NE(none.message.find("nothing: no images"), std::string::npos) << none.message;

  // Two views only: too few to calibrate.
  fs::create_directories(dir / "two");
  for (int i = 0; i < 2; ++i)
    fs::copy_file(files[i], dir / "two" / fs::path(files[i]).filename());
  const ViewSet two = DetectViewsInImages((dir / "two").string(), board, {});
  EXPECT_EQ(two.status, ViewSetStatus::kTooFewViews);
  EXPECT_NE(two.message.find("found in only 2 of 2 images"), std::string::npos)
      << two.message;

  // A view of another size among them.
  cv::Mat small = cv::imread(files[0], cv::IMREAD_UNCHANGED);
  cv::resize(small, small, cv::Size(320, 240));
  cv::imwrite((dir / "two" / "zz_small.png").string(), small);
  const ViewSet sizes = DetectViewsInImages((dir / "two").string(), board, {});
  EXPECT_EQ(sizes.status, ViewSetStatus::kSizeMismatch);
  EXPECT_NE(sizes.message.find("zz_small.png: image is 320 x 240, the others 640 x 480"),
            std::string::npos)
      << sizes.message;

  // A file that is not an image.
  fs::remove(dir / "two" / "zz_small.png");
  std::ofstream(dir / "two" / "zz_broken.png") << "not a png";
  const ViewSet broken = DetectViewsInImages((dir / "two").string(), board, {});
  EXPECT_EQ(broken.status, ViewSetStatus::kUnreadableInput);
  EXPECT_NE(broken.message.find("zz_broken.png: "), std::string::npos) << broken.message;

  // A cache that is not one.
  ViewSetOptions cached;
  cached.cache_path = (dir / "cache.json").string();
  std::ofstream(cached.cache_path) << "{ not json";
  const ViewSet cache = DetectViewsInImages(kLeftFolder, board, cached);
  EXPECT_EQ(cache.status, ViewSetStatus::kCacheUnreadable);
  EXPECT_FALSE(cache.message.empty());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dockbench::calib

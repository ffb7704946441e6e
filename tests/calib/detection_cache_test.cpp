// The detection cache (calib/detection_cache.h) alone: what it gives back,
// when it refuses an entry (other stamp, other settings, ids beyond the
// target) and that it never takes another file for a cache.
#include "dockbench/calib/detection_cache.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "fixtures.h"
#include "test_data.h"

namespace dockbench::calib {
namespace {

namespace fs = std::filesystem;

fs::path Scratch() { return test_fixtures::ScratchDir("dockbench_detection_cache"); }

ViewDetection Found(const std::string& name) {
  ViewDetection d;
  d.image_path = name;
  d.readable = d.found = true;
  d.width_px = 640;
  d.height_px = 480;
  d.point_ids = {0, 1, 2};
  d.corners_px = {{10.25, 20.5}, {30.125, 40.0}, {50.0, 60.0625}};
  return d;
}

TEST(DetectionCache, AnEntryComesBackOnlyForItsNameStampAndTarget) {
  const CalibrationTarget board = test_data::OpenCvLeftBoard();
  const std::string key = DetectionSettingsKey(board, DetectionOptions{});
  DetectionCache cache = DetectionCache::Parse("", "mem", key, nullptr);
  EXPECT_EQ(cache.size(), 0);
  cache.Store("a.png", "100:5", Found("a.png"));
  std::string note;
  const DetectionCache back = DetectionCache::Parse(cache.ToJson(), "mem", key, &note);
  ASSERT_EQ(back.size(), 1) << note;
  const auto hit = back.Find("a.png", "100:5", board.NumPoints());
  ASSERT_TRUE(hit);
  EXPECT_TRUE(hit->found);
  EXPECT_EQ(hit->point_ids, Found("a.png").point_ids);
  for (std::size_t i = 0; i < hit->corners_px.size(); ++i)
    EXPECT_EQ(hit->corners_px[i], Found("a.png").corners_px[i]);  // every digit
  EXPECT_FALSE(back.Find("a.png", "101:5", board.NumPoints()));   // the image changed
  EXPECT_FALSE(back.Find("b.png", "100:5", board.NumPoints()));
  EXPECT_FALSE(back.Find("a.png", "100:5", 2));  // id 2 is beyond a 2-point target
}

TEST(DetectionCache, OtherSettingsOrCorruptEntriesStartAfreshAndSayWhy) {
  const CalibrationTarget board = test_data::OpenCvLeftBoard();
  DetectionOptions other;
  other.use_sector_based = !other.use_sector_based;
  const std::string key = DetectionSettingsKey(board, DetectionOptions{});
  ASSERT_NE(key, DetectionSettingsKey(board, other));
  DetectionCache cache = DetectionCache::Parse("", "mem", key, nullptr);
  cache.Store("a.png", "1:1", Found("a.png"));
  std::string note;
  EXPECT_EQ(DetectionCache::Parse(cache.ToJson(), "cache.json",
                                  DetectionSettingsKey(board, other), &note)
                .size(),
            0);
  EXPECT_NE(note.find("cache.json"), std::string::npos) << note;
  note.clear();
  std::string corrupt = cache.ToJson();
  const std::size_t at = corrupt.find("10.25");
  ASSERT_NE(at, std::string::npos);
  corrupt.replace(at, 5, "\"x\"");
  EXPECT_EQ(DetectionCache::Parse(corrupt, "cache.json", key, &note).size(), 0);
  EXPECT_FALSE(note.empty());
}

TEST(DetectionCache, SavesAtomicallyAndRefusesAFileThatIsNotACache) {
  const CalibrationTarget board = test_data::OpenCvLeftBoard();
  const std::string key = DetectionSettingsKey(board, DetectionOptions{});
  const fs::path dir = Scratch();
  std::string note, error;
  const auto empty =
      DetectionCache::Load((dir / "none.json").string(), key, &note, &error);
  ASSERT_TRUE(empty) << error;  // a missing file is an empty cache
  EXPECT_EQ(empty->size(), 0);
  DetectionCache cache = *empty;
  cache.Store("a.png", "1:1", Found("a.png"));
  ASSERT_TRUE(cache.Save((dir / "cache.json").string(), &error)) << error;
  const auto loaded =
      DetectionCache::Load((dir / "cache.json").string(), key, &note, &error);
  ASSERT_TRUE(loaded) << error;
  EXPECT_EQ(loaded->size(), 1);
  // A user's file named by mistake: refused, so that saving cannot overwrite it.
  const fs::path mine = dir / "camera.yaml";
  std::ofstream(mine) << "image_width: 640\n";
  error.clear();
  EXPECT_FALSE(DetectionCache::Load(mine.string(), key, &note, &error));
  EXPECT_NE(error.find("camera.yaml"), std::string::npos) << error;
  std::ifstream in(mine);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "image_width: 640\n");
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename());
  EXPECT_EQ(names.size(), 2u);  // cache.json and camera.yaml: no temporary left
  fs::remove_all(dir);
}

TEST(DetectionCache, AFileStampIsSizeAndTimeAndEmptyForNoFile) {
  const fs::path dir = Scratch();
  const fs::path f = dir / "img.png";
  std::ofstream(f) << "12345";
  const std::string stamp = FileStamp(f.string());
  EXPECT_EQ(stamp.rfind("5:", 0), 0u) << stamp;
  EXPECT_EQ(FileStamp((dir / "missing.png").string()), "");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dockbench::calib
